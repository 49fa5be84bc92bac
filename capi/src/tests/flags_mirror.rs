//! `capi/src/flags.rs` is generated from the core's flag tables (`psmodel::flags`): the
//! C enums must be written out in the source for cbindgen, which does not expand
//! macros, so this test writes them from `ModelFlags::ALL`/`DESCRIPTIONS` and
//! `LimitFlags::ALL`/`DESCRIPTIONS`, and fails when the committed file differs
//! (regenerate with `cargo test -p psmodel-capi regenerate -- --ignored`, which also
//! regenerates the header).

use std::fmt::Write;

/// The C variant name of a short name: `mach_below_range` → `MachBelowRange`; a name
/// with a part that starts with a digit keeps its underscores (`atc_250_kt` →
/// `Atc_250_Kt`) so that cbindgen's upper snake case gives `ATC_250_KT`.
fn variant(name: &str) -> String {
    let parts: Vec<String> = name
        .split('_')
        .map(|p| {
            let mut c = p.chars();
            c.next()
                .map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
        })
        .collect();
    if name
        .split('_')
        .any(|p| p.starts_with(|c: char| c.is_ascii_digit()))
    {
        parts.join("_")
    } else {
        parts.concat()
    }
}

/// A doc comment, wrapped to the line length rustfmt keeps.
pub(super) fn doc(out: &mut String, indent: &str, text: &str) {
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && indent.len() + 4 + line.len() + 1 + word.len() > 92 {
            let _ = writeln!(out, "{indent}/// {line}");
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    let _ = writeln!(out, "{indent}/// {line}");
}

struct Set<'a> {
    c_name: &'a str,
    core: &'a str,
    doc: &'a str,
    flags: Vec<(u32, &'static str, &'static str)>,
}

fn write_set(out: &mut String, set: &Set) {
    doc(out, "", set.doc);
    out.push_str("#[repr(u32)]\n#[derive(Debug, Clone, Copy, PartialEq, Eq)]\n");
    let _ = writeln!(out, "pub enum {} {{", set.c_name);
    for (bits, name, text) in &set.flags {
        doc(out, "    ", text);
        let v = variant(name);
        if v.contains('_') {
            out.push_str("    #[allow(non_camel_case_types)]\n");
        }
        let _ = writeln!(out, "    {v} = 1 << {},", bits.trailing_zeros());
    }
    out.push_str("}\n\n");
    let _ = writeln!(out, "impl {} {{", set.c_name);
    let _ = writeln!(
        out,
        "    /// Every C flag with the core flag's short name (the C name is its upper case)."
    );
    let _ = writeln!(
        out,
        "    pub const ALL: [({}, &'static str); {}] = [",
        set.c_name,
        set.flags.len()
    );
    for (_, name, _) in &set.flags {
        let _ = writeln!(
            out,
            "        ({}::{}, \"{name}\"),",
            set.c_name,
            variant(name)
        );
    }
    out.push_str("    ];\n}\n\n");
    out.push_str("const _: () = {\n");
    for (_, name, _) in &set.flags {
        let _ = writeln!(
            out,
            "    assert!({}::{} as u32 == {}::{}.bits());",
            set.c_name,
            variant(name),
            set.core,
            name.to_uppercase()
        );
    }
    let _ = writeln!(
        out,
        "    assert!({}::ALL.len() == {}::ALL.len());",
        set.c_name, set.core
    );
    out.push_str("};\n");
}

/// The text of `capi/src/flags.rs`.
pub fn flags_source() -> String {
    use psmodel::flags::{LimitFlags, ModelFlags};
    let mut out = String::from(
        "//! The bits of `model_flags` and `limit_flags`, as C enums. Generated from the core's\n\
         //! flag tables (`psmodel::flags`) by `capi/src/tests/flags_mirror.rs`; do not edit:\n\
         //! regenerate with `cargo test -p psmodel-capi regenerate -- --ignored`.\n\n\
         use psmodel::flags::{LimitFlags, ModelFlags};\n\n",
    );
    let model = Set {
        c_name: "PsmModelFlag",
        core: "ModelFlags",
        doc: "Bits of `PsmPointResult.model_flags`: out-of-model conditions (a result is still given).",
        flags: ModelFlags::ALL
            .iter()
            .zip(ModelFlags::DESCRIPTIONS)
            .map(|((f, n), d)| (f.bits(), *n, d))
            .collect(),
    };
    let limits = Set {
        c_name: "PsmLimitFlag",
        core: "LimitFlags",
        doc: "Bits of a limit-flags value: the operating limits (Section 5) a point violates.",
        flags: LimitFlags::ALL
            .iter()
            .zip(LimitFlags::DESCRIPTIONS)
            .map(|((f, n), d)| (f.bits(), *n, d))
            .collect(),
    };
    write_set(&mut out, &model);
    out.push('\n');
    write_set(&mut out, &limits);
    out
}

/// `text` as `cargo fmt` leaves it (the committed file is formatted with the rest).
fn rustfmt(text: &str) -> String {
    use std::io::Write as _;
    use std::process::{Command, Stdio};
    let mut child = Command::new("rustfmt")
        .args(["--edition", "2021", "--emit", "stdout", "--quiet"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("rustfmt (installed with the toolchain's rustfmt component) runs");
    child
        .stdin
        .take()
        .expect("stdin is piped")
        .write_all(text.as_bytes())
        .expect("rustfmt reads the source");
    let out = child.wait_with_output().expect("rustfmt finishes");
    assert!(
        out.status.success(),
        "rustfmt failed on the generated source"
    );
    String::from_utf8(out.stdout).expect("rustfmt writes UTF-8")
}

/// `capi/src/<file>`.
fn source_path(file: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("src")
        .join(file)
}

/// Writes the generated source `capi/src/<file>`, formatted (for `regenerate`).
pub(super) fn write_generated(file: &str, text: &str) {
    std::fs::write(source_path(file), rustfmt(text)).unwrap();
}

/// Fails unless the committed `capi/src/<file>` is `text` as generated and formatted.
pub(super) fn assert_generated(file: &str, text: &str) {
    let committed = std::fs::read_to_string(source_path(file)).unwrap();
    assert!(
        committed == rustfmt(text),
        "capi/src/{file} is out of date: regenerate it with \
         `cargo test -p psmodel-capi regenerate -- --ignored`"
    );
}

#[test]
fn flags_source_is_generated_from_the_core_tables() {
    assert_generated("flags.rs", &flags_source());
}

/// Writes capi/src/flags.rs (called by the header's `regenerate`).
pub fn write_flags_source() {
    write_generated("flags.rs", &flags_source());
}

#[test]
fn variant_names() {
    assert_eq!(variant("mach_below_range"), "MachBelowRange");
    assert_eq!(variant("thrust_below_eq24_range"), "ThrustBelowEq24Range");
    assert_eq!(variant("atc_250_kt"), "Atc_250_Kt");
}
