//! Gives libpsmodel.so an ELF SONAME, `libpsmodel.so.<major>` (the crate's major
//! version), so that programs record that name and an installed library can follow the
//! usual Linux layout: libpsmodel.so.X.Y.Z, with the symlinks libpsmodel.so.X (what the
//! loader opens) and libpsmodel.so (what the linker finds); `cmake --install` of
//! examples_c/ installs them.
//!
//! Why `rustc-link-arg` and not `rustc-cdylib-link-arg`: Cargo passes a dependency's
//! `rustc-cdylib-link-arg` on to every cdylib that depends on it
//! (rust-lang/cargo#9562), after the dependent's own arguments, so the FMU's
//! PollSchumann.so (a cdylib linking this crate's rlib) would be given the SONAME
//! libpsmodel.so.0 too, and a process that loaded the FMU would then take it for
//! libpsmodel. `rustc-link-arg` reaches only this package's own linked targets: the
//! cdylib, and also the `psmodel` executable, tests and benches, which thereby carry a
//! DT_SONAME entry that nothing reads (the dynamic loader looks up only libraries by
//! SONAME). The staticlib and rlib are not linked, so they are unaffected.
//!
//! Only ELF targets whose linkers take `-soname` get it; macOS (install names) and
//! Windows (DLLs) are left alone.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if elf_with_soname(&os) {
        let major = std::env::var("CARGO_PKG_VERSION_MAJOR")
            .expect("cargo sets CARGO_PKG_VERSION_MAJOR for build scripts");
        println!("cargo:rustc-link-arg=-Wl,-soname,libpsmodel.so.{major}");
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
