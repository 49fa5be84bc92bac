//! Helpers shared by the tests of the C ABI.
#![allow(dead_code)]

use crate::*;
use std::ffi::{c_char, CStr, CString};

/// The last error message of this thread.
pub fn message() -> String {
    // SAFETY: psm_last_error_message never returns NULL and the text is NUL-terminated.
    unsafe { CStr::from_ptr(psm_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

/// A C string from a Rust string.
pub fn c(s: &str) -> CString {
    CString::new(s).unwrap()
}

/// A new aircraft handle from the embedded database (panics on failure).
pub fn aircraft(code: &str) -> *mut PsmAircraft {
    let mut h: *mut PsmAircraft = std::ptr::null_mut();
    let code = c(code);
    // SAFETY: valid C string and out pointer.
    let s = unsafe { psm_aircraft_new(code.as_ptr(), &mut h) };
    assert_eq!(s, PsmStatus::PsmOk, "{}", message());
    assert!(!h.is_null());
    h
}

/// Frees a handle.
pub fn free(h: *mut PsmAircraft) {
    // SAFETY: h came from psm_aircraft_new.
    unsafe { psm_aircraft_free(h) };
}

/// A C string pointer as a Rust string.
pub fn text(p: *const c_char) -> String {
    assert!(!p.is_null());
    // SAFETY: non-NULL, NUL-terminated by the API's contract.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The A320 cruise point used throughout: 65 t, M0.78, FL350, ISA.
pub fn cruise() -> PsmFlightState {
    psm_flight_state_steady(65_000.0, 0.78, 350.0)
}

/// Asserts that a call failed with `status` and that the message contains every part.
pub fn assert_failed(got: PsmStatus, status: PsmStatus, parts: &[&str]) {
    let m = message();
    assert_eq!(got, status, "message: {m}");
    for p in parts {
        assert!(m.contains(p), "message {m:?} lacks {p:?}");
    }
}
