//! Builds `PollSchumann.fmu`: a release build of the psmodel-fmu cdylib, then a ZIP
//! (deflate, forward slashes) with `modelDescription.xml`,
//! `binaries/linux64/PollSchumann.so` (cargo's `libpsmodel_fmu.so`, renamed: FMI wants
//! the model identifier without a `lib` prefix) and `documentation/index.html`.
//!
//! With `--fmi-version 3` the same binary is packed as an FMI 3.0 Co-Simulation FMU:
//! the FMI 3.0 description of the same variable table and
//! `binaries/x86_64-linux/PollSchumann.so`.
//!
//! Usage: `cargo run --release -p psmodel-fmu --bin build-fmu -- [-o OUT.fmu]
//! [--fmi-version 2|3] [--library PATH.so] [--extract DIR]`

use psmodel_fmu::documentation::index_html;
use psmodel_fmu::model_description::{model_description_xml, model_description_xml3};
use psmodel_fmu::variables::MODEL_IDENTIFIER;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

const USAGE: &str =
    "usage: build-fmu [-o OUT.fmu] [--fmi-version 2|3] [--library LIB.so] [--extract DIR]
  -o, --output PATH   the FMU to write (default: target/fmu/PollSchumann.fmu)
  --fmi-version N     2 (default): FMI 2.0 Co-Simulation; 3: FMI 3.0 Co-Simulation
  --library PATH      pack this shared library instead of building it with cargo
  --extract DIR       also write the unpacked FMU tree into DIR";

struct Args {
    output: PathBuf,
    fmi3: bool,
    library: Option<PathBuf>,
    extract: Option<PathBuf>,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        output: PathBuf::from("target/fmu").join(format!("{MODEL_IDENTIFIER}.fmu")),
        library: None,
        extract: None,
        fmi3: false,
    };
    let mut it = std::env::args_os().skip(1);
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .map(PathBuf::from)
                .ok_or_else(|| format!("{name} needs a value\n{USAGE}"))
        };
        match a.to_str() {
            Some("-o" | "--output") => args.output = value("--output")?,
            Some("--library") => args.library = Some(value("--library")?),
            Some("--extract") => args.extract = Some(value("--extract")?),
            Some("--fmi-version") => {
                args.fmi3 = match value("--fmi-version")?.to_str() {
                    Some("2") => false,
                    Some("3") => true,
                    _ => return Err(format!("--fmi-version is 2 or 3\n{USAGE}")),
                }
            }
            Some("-h" | "--help") => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            _ => return Err(format!("unknown argument {a:?}\n{USAGE}")),
        }
    }
    Ok(args)
}

/// The FMI platform directory of the machine this runs on (the library is built for it).
fn platform() -> Result<&'static str, String> {
    if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
        Ok("linux64")
    } else {
        Err("only x86_64 Linux (binaries/linux64) is supported by this packer".into())
    }
}

/// Runs `cargo build --release --lib` for this package and returns the cdylib's path,
/// read from cargo's JSON messages (so CARGO_TARGET_DIR and the like are honoured).
fn build_library() -> Result<PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
    let output = Command::new(&cargo)
        .arg("build")
        .arg("--release")
        .arg("--lib")
        .arg("--manifest-path")
        .arg(&manifest)
        .arg("--message-format=json-render-diagnostics")
        .stdin(Stdio::null())
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run {cargo:?}: {e}"))?;
    if !output.status.success() {
        return Err(format!("cargo build failed ({})", output.status));
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    for line in stdout.lines() {
        let Ok(msg) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        if msg["reason"] != "compiler-artifact" || msg["target"]["name"] != "psmodel_fmu" {
            continue;
        }
        if let Some(files) = msg["filenames"].as_array() {
            for f in files.iter().filter_map(|f| f.as_str()) {
                if f.ends_with(".so") {
                    return Ok(PathBuf::from(f));
                }
            }
        }
    }
    Err("cargo did not report the psmodel_fmu shared library".into())
}

/// The files of the FMU: (path inside the archive, contents, unix mode).
fn entries(library: &[u8], platform: &str, fmi3: bool) -> Vec<(String, Vec<u8>, u32)> {
    let (xml, platform) = if fmi3 {
        // FMI 3.0 names platforms by architecture-OS tuples.
        (model_description_xml3(), "x86_64-linux")
    } else {
        (model_description_xml(), platform)
    };
    vec![
        ("modelDescription.xml".to_string(), xml.into_bytes(), 0o644),
        (
            format!("binaries/{platform}/{MODEL_IDENTIFIER}.so"),
            library.to_vec(),
            0o755,
        ),
        (
            "documentation/index.html".to_string(),
            index_html().into_bytes(),
            0o644,
        ),
    ]
}

fn write_zip(path: &Path, files: &[(String, Vec<u8>, u32)]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| err(&e))?;
    }
    let tmp = path.with_extension("fmu.part");
    let file = std::fs::File::create(&tmp).map_err(|e| err(&e))?;
    let mut zip = ZipWriter::new(file);
    let base = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let dirs = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Stored)
        .unix_permissions(0o755);
    let mut made: Vec<String> = Vec::new();
    for (name, data, mode) in files {
        // Directory entries for each parent, once (some importers list them).
        let mut prefix = String::new();
        for part in name
            .split('/')
            .collect::<Vec<_>>()
            .iter()
            .rev()
            .skip(1)
            .rev()
        {
            prefix.push_str(part);
            prefix.push('/');
            if !made.contains(&prefix) {
                zip.add_directory(prefix.as_str(), dirs)
                    .map_err(|e| err(&e))?;
                made.push(prefix.clone());
            }
        }
        zip.start_file(name.as_str(), base.unix_permissions(*mode))
            .map_err(|e| err(&e))?;
        zip.write_all(data).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    std::fs::rename(&tmp, path).map_err(|e| err(&e))
}

fn extract(dir: &Path, files: &[(String, Vec<u8>, u32)]) -> Result<(), String> {
    for (name, data, _) in files {
        let path = dir.join(name);
        let err = |e: std::io::Error| format!("{}: {e}", path.display());
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(err)?;
        }
        std::fs::write(&path, data).map_err(err)?;
    }
    Ok(())
}

fn run() -> Result<PathBuf, String> {
    let args = parse_args()?;
    let platform = platform()?;
    let library_path = match &args.library {
        Some(p) => p.clone(),
        None => build_library()?,
    };
    let library =
        std::fs::read(&library_path).map_err(|e| format!("{}: {e}", library_path.display()))?;
    let files = entries(&library, platform, args.fmi3);
    write_zip(&args.output, &files)?;
    if let Some(dir) = &args.extract {
        extract(dir, &files)?;
    }
    Ok(args.output)
}

fn main() -> ExitCode {
    match run() {
        Ok(path) => {
            println!("{}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("build-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}
