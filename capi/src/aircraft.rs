//! The aircraft: the embedded database's codes, and an opaque, immutable handle made
//! from a type code (embedded database) or from a user CSV file plus a code.

use super::aircraft_info::PsmAircraftInfo;
use super::args::{input, output, string};
use super::status::{guard, guard_value, Failure, PsmStatus};
use psmodel::aircraft::{Aircraft, AircraftDatabase};
use std::ffi::{c_char, CString};

/// An aircraft ready for evaluation (one row of Tables 1 and 2 plus the quantities
/// derived from it). Opaque; create it with `psm_aircraft_new` or
/// `psm_aircraft_from_csv`, release it with `psm_aircraft_free`.
///
/// Immutable after creation: one handle may be used by any number of threads at once.
pub struct PsmAircraft {
    aircraft: Aircraft,
    code: CString,
}

// The header promises that one handle may be used by any number of threads at once, and
// C code will move and share it freely: this stops the build if a field ever makes
// `PsmAircraft` not `Send + Sync` (at no run-time cost).
const _: () = {
    const fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<PsmAircraft>();
};

impl PsmAircraft {
    fn new(aircraft: Aircraft) -> Box<PsmAircraft> {
        // An ICAO code read from CSV text contains no NUL byte.
        let code = CString::new(aircraft.icao().replace('\0', "")).unwrap_or_default();
        Box::new(PsmAircraft { aircraft, code })
    }

    /// The core aircraft behind the handle.
    pub fn aircraft(&self) -> &Aircraft {
        &self.aircraft
    }
}

/// Checks a handle argument.
///
/// # Safety
/// A non-NULL `ptr` must come from `psm_aircraft_new`/`psm_aircraft_from_csv` and not
/// have been freed.
#[inline]
pub(crate) unsafe fn handle<'a>(ptr: *const PsmAircraft) -> Result<&'a Aircraft, Failure> {
    // SAFETY: forwarded contract.
    unsafe { input(ptr, "aircraft") }.map(|h| &h.aircraft)
}

/// Number of aircraft types in the embedded database (Tables 1 and 2: 67).
#[no_mangle]
pub extern "C" fn psm_database_count() -> usize {
    guard_value("psm_database_count", 0, || {
        AircraftDatabase::embedded().len()
    })
}

/// The ICAO type code of the embedded aircraft at `index` (0 ≤ index <
/// `psm_database_count()`), in database order.
///
/// On success `*code` points to a static NUL-terminated string (never freed).
///
/// # Safety
/// `code` must be NULL or point to writable storage for one pointer.
#[no_mangle]
pub unsafe extern "C" fn psm_database_code(index: usize, code: *mut *const c_char) -> PsmStatus {
    guard("psm_database_code", || {
        let out = output(code, "code")?;
        // The embedded database lives in static storage (no heap): the code is static.
        let db = AircraftDatabase::embedded();
        let a = db.by_index(index).ok_or_else(|| {
            Failure::argument(format!(
                "index = {index} is invalid (allowed: 0 to {})",
                db.len().saturating_sub(1)
            ))
        })?;
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(a.icao_c_str().as_ptr()) };
        Ok(())
    })
}

/// Creates an aircraft from its ICAO type code in the embedded database.
///
/// # Parameters
/// - `code`: the ICAO type designator, NUL-terminated, case-insensitive (e.g. "A320").
/// - `aircraft`: where the new handle is written.
///
/// # Returns
/// `PSM_OK`; `PSM_ERR_UNKNOWN_AIRCRAFT` for a code not in the database (the message
/// has suggestions); `PSM_ERR_NULL_POINTER` or `PSM_ERR_INVALID_ARGUMENT` (not
/// UTF-8) for a bad argument. On failure `*aircraft` is left unchanged.
///
/// # Memory and lifetimes
/// The handle is allocated by the library and owned by the caller: release it once
/// with `psm_aircraft_free`. `code` is only read during the call.
///
/// # Thread safety
/// The handle is immutable: any number of threads may use it at once.
///
/// # Safety
/// `code` must be NULL or a NUL-terminated string; `aircraft` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_aircraft_new(
    code: *const c_char,
    aircraft: *mut *mut PsmAircraft,
) -> PsmStatus {
    guard("psm_aircraft_new", || {
        // SAFETY: forwarded contract.
        let code = unsafe { string(code, "code") }?;
        let out = output(aircraft, "aircraft")?;
        let a = AircraftDatabase::embedded().get(code)?.clone();
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(Box::into_raw(PsmAircraft::new(a))) };
        Ok(())
    })
}

/// Creates an aircraft from a user CSV file with the columns of data/aircraft.csv.
///
/// # Parameters
/// - `path`: the file, NUL-terminated (bytes, as the operating system takes them).
/// - `code`: the ICAO type code of the row to use, NUL-terminated, case-insensitive.
/// - `aircraft`: where the new handle is written.
///
/// # Returns
/// `PSM_OK`; `PSM_ERR_IO` if the file cannot be read; `PSM_ERR_BAD_DATA` if a row is
/// malformed or a value is out of its range (the message names row, column and
/// value); `PSM_ERR_UNKNOWN_AIRCRAFT` if the code is not in the file;
/// `PSM_ERR_NULL_POINTER` for a NULL pointer. On failure `*aircraft` is left
/// unchanged.
///
/// # Memory and lifetimes
/// The whole file is read and checked during the call and then released; the handle
/// keeps only its own row. It is owned by the caller: release it once with
/// `psm_aircraft_free`. `path` and `code` are only read during the call.
///
/// # Thread safety
/// As `psm_aircraft_new`.
///
/// # Safety
/// `path` and `code` must be NULL or NUL-terminated strings; `aircraft` NULL or
/// writable.
#[no_mangle]
pub unsafe extern "C" fn psm_aircraft_from_csv(
    path: *const c_char,
    code: *const c_char,
    aircraft: *mut *mut PsmAircraft,
) -> PsmStatus {
    guard("psm_aircraft_from_csv", || {
        if path.is_null() {
            return Err(crate::status::Failure::null("path"));
        }
        // A POSIX path is bytes, not necessarily UTF-8.
        // SAFETY: non-NULL; NUL termination is the caller's contract.
        let path_bytes = unsafe { std::ffi::CStr::from_ptr(path) }.to_bytes();
        #[cfg(unix)]
        let path = std::path::PathBuf::from(
            <std::ffi::OsStr as std::os::unix::ffi::OsStrExt>::from_bytes(path_bytes),
        );
        #[cfg(not(unix))]
        let path = std::path::PathBuf::from(String::from_utf8_lossy(path_bytes).into_owned());
        // SAFETY: forwarded contract.
        let code = unsafe { string(code, "code") }?;
        let out = output(aircraft, "aircraft")?;
        let db = AircraftDatabase::from_csv_path(&path)?;
        let a = db.get(code)?.clone();
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(Box::into_raw(PsmAircraft::new(a))) };
        Ok(())
    })
}

/// Releases an aircraft handle.
///
/// # Parameters
/// - `aircraft`: a handle from `psm_aircraft_new` or `psm_aircraft_from_csv`, or NULL
///   (then nothing happens).
///
/// # Memory and lifetimes
/// The handle and the strings it owns (`psm_aircraft_code`) are freed: neither may be
/// used afterwards, and the handle must not be freed twice.
///
/// # Thread safety
/// No other thread may be using the handle during or after the call.
///
/// # Safety
/// `aircraft` must be NULL or a live handle from `psm_aircraft_new`/`_from_csv`.
#[no_mangle]
pub unsafe extern "C" fn psm_aircraft_free(aircraft: *mut PsmAircraft) {
    guard_value("psm_aircraft_free", (), || {
        if !aircraft.is_null() {
            // SAFETY: the pointer came from Box::into_raw in this module.
            drop(unsafe { Box::from_raw(aircraft) });
        }
    })
}

/// The ICAO type code of an aircraft. On success `*code` points to a NUL-terminated
/// string owned by the handle, valid until `psm_aircraft_free`.
///
/// # Safety
/// `aircraft` must be NULL or a live handle; `code` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_aircraft_code(
    aircraft: *const PsmAircraft,
    code: *mut *const c_char,
) -> PsmStatus {
    guard("psm_aircraft_code", || {
        // SAFETY: forwarded contract.
        let h = unsafe { input(aircraft, "aircraft") }?;
        let out = output(code, "code")?;
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(h.code.as_ptr()) };
        Ok(())
    })
}

/// Every value of an aircraft's record and the derived quantities.
///
/// # Safety
/// `aircraft` must be NULL or a live handle; `info` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_aircraft_info(
    aircraft: *const PsmAircraft,
    info: *mut PsmAircraftInfo,
) -> PsmStatus {
    guard("psm_aircraft_info", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        let out = output(info, "info")?;
        let value = PsmAircraftInfo::of(a);
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(value) };
        Ok(())
    })
}
