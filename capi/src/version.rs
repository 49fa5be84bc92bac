//! The library version, for a program to check that the library it loaded matches the
//! header it was compiled with (`PSM_VERSION_*` macros, written into the header by
//! cbindgen.toml's `after_includes`; a test checks both against Cargo.toml).

use super::status::guard_value;
use std::ffi::c_char;

/// The version as "MAJOR.MINOR.PATCH", NUL-terminated, from Cargo.toml.
const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");

/// MAJOR·10000 + MINOR·100 + PATCH, computed at compile time from Cargo.toml.
pub const VERSION_NUMBER: u32 = {
    const fn parse(s: &str) -> u32 {
        let b = s.as_bytes();
        let mut i = 0;
        let mut n = 0;
        while i < b.len() {
            n = n * 10 + (b[i] - b'0') as u32;
            i += 1;
        }
        n
    }
    parse(env!("CARGO_PKG_VERSION_MAJOR")) * 10_000
        + parse(env!("CARGO_PKG_VERSION_MINOR")) * 100
        + parse(env!("CARGO_PKG_VERSION_PATCH"))
};

/// The library's version string, "MAJOR.MINOR.PATCH" (compare with
/// `PSM_VERSION_STRING`). Never NULL; static.
#[no_mangle]
pub extern "C" fn psm_version() -> *const c_char {
    guard_value("psm_version", VERSION.as_ptr().cast(), || {
        VERSION.as_ptr().cast()
    })
}

/// The library's version as MAJOR·10000 + MINOR·100 + PATCH (compare with
/// `PSM_VERSION_NUMBER` to check that the header and the loaded library agree).
#[no_mangle]
pub extern "C" fn psm_version_number() -> u32 {
    guard_value("psm_version_number", VERSION_NUMBER, || VERSION_NUMBER)
}
