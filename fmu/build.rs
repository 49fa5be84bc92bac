//! Keeps the FMU binary's exports to the 34 fmi2* functions: without this, every
//! `#[no_mangle]` function of the core's C API (psm_*) linked in from the psmodel rlib
//! would be exported by PollSchumann.so too. `--exclude-libs=ALL` hides symbols that
//! come from archives (rlibs); the fmi2* functions of this crate's own objects stay.
fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs=ALL");
    }
}
