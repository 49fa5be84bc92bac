//! Gives libpsmodel.so an ELF SONAME, `libpsmodel.so.<major>` (the package's major
//! version), so that programs record that name and an installed library can follow the
//! usual Linux layout: libpsmodel.so.X.Y.Z, with the symlinks libpsmodel.so.X (what the
//! loader opens) and libpsmodel.so (what the linker finds); `cmake --install` of
//! examples_c/ installs them.
//!
//! A program linked against the build tree (`-L target/release -lpsmodel`) records the
//! SONAME too, so the loader looks for `libpsmodel.so.<major>` there: this script also
//! puts that symlink (to `libpsmodel.so`) next to the library cargo is about to write,
//! so the build tree works as it is. (Cargo has no post-build step; a symlink made
//! before its target exists becomes valid when cargo writes the library.)
//!
//! `rustc-cdylib-link-arg` reaches the cdylib of this package only: nothing depends on
//! this package, so the SONAME cannot leak into another library (the FMU links the
//! `psmodel` core, which has no C symbols and no link arguments).
//!
//! Only ELF targets whose linkers take `-soname` get it; macOS (install names) and
//! Windows (DLLs) are left alone.
use std::path::{Path, PathBuf};

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if !elf_with_soname(&os) {
        return;
    }
    let major = std::env::var("CARGO_PKG_VERSION_MAJOR")
        .expect("cargo sets CARGO_PKG_VERSION_MAJOR for build scripts");
    let soname = format!("libpsmodel.so.{major}");
    println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,{soname}");
    if let Some(dir) = profile_dir() {
        link_soname(&dir, &soname);
    }
}

/// Target operating systems whose shared libraries are ELF files linked by GNU ld, gold,
/// lld or mold, all of which take `-soname`. examples_c/CMakeLists.txt keeps the same
/// list (PSMODEL_SONAME).
fn elf_with_soname(target_os: &str) -> bool {
    matches!(
        target_os,
        "linux" | "android" | "freebsd" | "dragonfly" | "netbsd" | "openbsd"
    )
}

/// Where cargo puts the package's libraries (`target/<profile>` or
/// `target/<triple>/<profile>`): three levels above OUT_DIR
/// (`<profile>/build/<package>-<hash>/out`).
fn profile_dir() -> Option<PathBuf> {
    let out = PathBuf::from(std::env::var_os("OUT_DIR")?);
    let dir = out.parent()?.parent()?.parent()?.to_path_buf();
    dir.join("build").is_dir().then_some(dir)
}

/// `dir/<soname>` → `libpsmodel.so`, unless a file of that name is already there. A
/// failure only costs the convenience, so it is reported as a warning.
fn link_soname(dir: &Path, soname: &str) {
    let link = dir.join(soname);
    if link.symlink_metadata().is_ok() {
        return;
    }
    #[cfg(unix)]
    if let Err(e) = std::os::unix::fs::symlink("libpsmodel.so", &link) {
        println!("cargo:warning=could not create {}: {e}", link.display());
    }
}
