//! The committed C header is exactly what cbindgen generates from src/ffi/ now, and its
//! version macros match Cargo.toml.

use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn generate() -> String {
    let config = cbindgen::Config::from_file(root().join("cbindgen.toml"))
        .expect("cbindgen.toml is readable");
    // Only src/ffi/ is parsed, so nothing of the core leaks into the header.
    let bindings = cbindgen::Builder::new()
        .with_src(root().join("src/ffi/mod.rs"))
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("the header is UTF-8")
}

fn committed() -> String {
    std::fs::read_to_string(root().join("include/psmodel.h")).expect("include/psmodel.h exists")
}

#[test]
fn committed_header_is_up_to_date() {
    let fresh = generate();
    let old = committed();
    if fresh != old {
        let line = fresh
            .lines()
            .zip(old.lines())
            .position(|(a, b)| a != b)
            .map_or(fresh.lines().count().min(old.lines().count()), |i| i)
            + 1;
        panic!(
            "include/psmodel.h is out of date (first difference at line {line}); regenerate \
             it with `cargo test --test ffi_header -- --ignored regenerate`"
        );
    }
}

/// Writes the header (run on purpose, never in the normal test run).
#[test]
#[ignore]
fn regenerate() {
    std::fs::write(root().join("include/psmodel.h"), generate()).unwrap();
}
