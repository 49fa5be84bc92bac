//! Status codes, the thread-local last-error message and the panic boundary.
//!
//! Every exported function runs inside [`guard`] (or [`guard_value`]): a Rust panic is
//! caught there and becomes `PSM_ERR_INTERNAL`, so nothing unwinds into C.

use psmodel::error::{MessageValue, ModelError};
use std::cell::RefCell;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What a fallible function reports. The numbers are part of the ABI: they are never
/// changed or reused.
/// cbindgen:prefix-with-name=false
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(clippy::enum_variant_names)]
pub enum PsmStatus {
    /// Success; the outputs are written.
    PsmOk = 0,
    /// A required pointer argument is NULL (the message names it).
    PsmErrNullPointer = 1,
    /// A non-physical argument is malformed: an unknown enum value, a 0/1 flag with
    /// another value, a string that is not UTF-8, an index past the end, a misaligned
    /// pointer, or a combination of arguments that contradict each other.
    PsmErrInvalidArgument = 2,
    /// A physical input is NaN, infinite or outside the range the model accepts (the
    /// message names the field, the value and the allowed range).
    PsmErrOutOfRange = 3,
    /// No aircraft with this ICAO type code (the message suggests near matches).
    PsmErrUnknownAircraft = 4,
    /// An aircraft CSV file is malformed (the message names row, column and value).
    PsmErrBadData = 5,
    /// A file could not be read.
    PsmErrIo = 6,
    /// Reserved: returned by no call (the model's iteration cannot fail; a point whose
    /// mass-loss iteration stops short of its tolerance is flagged
    /// `PSM_MODEL_FLAG_MASS_LOSS_NOT_CONVERGED`). Kept so that no code moves.
    PsmErrNoSolution = 7,
    /// Batch call: the arguments were valid but at least one row failed; the per-row
    /// status array says which, and the message describes the first failed row.
    PsmErrRowsFailed = 8,
    /// A bug in libpsmodel (a caught Rust panic). Please report it with the message.
    PsmErrInternal = 99,
}

/// The statuses' descriptions, one row per variant: the table gives `ALL`,
/// `description` and `from_code`. `description` is an exhaustive match built from the
/// same rows as `ALL`, so a variant missing here does not compile, and `ALL` cannot
/// miss one. (The enum itself is written out above for cbindgen, which does not expand
/// macros.)
macro_rules! status_table {
    ($($variant:ident => $text:literal,)*) => {
        impl PsmStatus {
            /// Every status, for tests and `psm_status_string`.
            pub const ALL: [PsmStatus; [$(PsmStatus::$variant),*].len()] =
                [$(PsmStatus::$variant),*];

            /// A short, static description.
            pub const fn description(self) -> &'static CStr {
                match self {
                    $(PsmStatus::$variant => $text,)*
                }
            }

            /// The status for a numeric code, if it is one.
            pub fn from_code(code: u32) -> Option<PsmStatus> {
                PsmStatus::ALL.into_iter().find(|s| *s as u32 == code)
            }
        }
    };
}

status_table! {
    PsmOk => c"success",
    PsmErrNullPointer => c"a required pointer argument is NULL",
    PsmErrInvalidArgument => c"invalid argument",
    PsmErrOutOfRange => c"input value NaN, infinite or out of range",
    PsmErrUnknownAircraft => c"unknown aircraft type code",
    PsmErrBadData => c"malformed aircraft data",
    PsmErrIo => c"file could not be read",
    PsmErrNoSolution => c"no solution found",
    PsmErrRowsFailed => c"one or more batch rows failed",
    PsmErrInternal => c"internal error in libpsmodel",
}

/// Why a call failed: a status and the text for `psm_last_error_message`.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub status: PsmStatus,
    pub message: String,
}

impl Failure {
    pub fn null(parameter: &str) -> Failure {
        Failure {
            status: PsmStatus::PsmErrNullPointer,
            message: format!("{parameter} is NULL"),
        }
    }

    pub fn argument(message: impl Into<String>) -> Failure {
        Failure {
            status: PsmStatus::PsmErrInvalidArgument,
            message: message.into(),
        }
    }

    pub fn out_of_range(field: &str, value: f64, allowed: &str) -> Failure {
        Failure {
            status: PsmStatus::PsmErrOutOfRange,
            message: format!(
                "{field} = {} is invalid (allowed: {allowed})",
                MessageValue(value)
            ),
        }
    }
}

/// The status a core error maps to.
pub fn status_of(error: &ModelError) -> PsmStatus {
    match error {
        ModelError::InvalidInput { .. } | ModelError::MassOutOfRange { .. } => {
            PsmStatus::PsmErrOutOfRange
        }
        ModelError::UnknownAircraft { .. } => PsmStatus::PsmErrUnknownAircraft,
        ModelError::Database { .. } | ModelError::DatabaseFile { .. } => PsmStatus::PsmErrBadData,
        ModelError::Io { .. } => PsmStatus::PsmErrIo,
    }
}

impl From<ModelError> for Failure {
    fn from(error: ModelError) -> Failure {
        Failure {
            status: status_of(&error),
            message: error.to_string(),
        }
    }
}

/// Capacity of the per-thread message buffer, bytes (including the terminating NUL).
pub const LAST_ERROR_CAPACITY: usize = 1024;

thread_local! {
    /// A fixed buffer, so the pointer handed out stays valid for the thread's lifetime.
    static LAST_ERROR: RefCell<[u8; LAST_ERROR_CAPACITY]> =
        const { RefCell::new([0; LAST_ERROR_CAPACITY]) };
}

/// Stores `function: message` as this thread's last error (truncated at a character
/// boundary to fit; NUL bytes replaced so the C string is not cut short).
pub fn set_last_error(function: &str, message: &str) {
    let text = format!("{function}: {message}");
    let _ = LAST_ERROR.try_with(|cell| {
        if let Ok(mut buf) = cell.try_borrow_mut() {
            let mut end = text.len().min(LAST_ERROR_CAPACITY - 1);
            while !text.is_char_boundary(end) {
                end -= 1;
            }
            for (dst, src) in buf.iter_mut().zip(text.as_bytes()[..end].iter()) {
                *dst = if *src == 0 { b'?' } else { *src };
            }
            buf[end] = 0;
        }
    });
}

/// This thread's last error as a Rust string (for tests).
pub fn last_error() -> String {
    LAST_ERROR
        .try_with(|cell| {
            let buf = cell.borrow();
            let end = buf.iter().position(|&b| b == 0).unwrap_or(0);
            String::from_utf8_lossy(&buf[..end]).into_owned()
        })
        .unwrap_or_default()
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// Runs the body of a status-returning entry point: maps a failure to its status and
/// message, and a panic to `PSM_ERR_INTERNAL`.
#[inline]
pub fn guard(function: &'static str, body: impl FnOnce() -> Result<(), Failure>) -> PsmStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => PsmStatus::PsmOk,
        Ok(Err(failure)) => {
            set_last_error(function, &failure.message);
            failure.status
        }
        Err(payload) => {
            set_last_error(
                function,
                &format!("internal error (Rust panic: {})", panic_text(&*payload)),
            );
            PsmStatus::PsmErrInternal
        }
    }
}

/// Runs the body of an entry point that returns a value, with `fallback` on a panic.
#[inline]
pub fn guard_value<T>(function: &'static str, fallback: T, body: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(value) => value,
        Err(payload) => {
            set_last_error(
                function,
                &format!("internal error (Rust panic: {})", panic_text(&*payload)),
            );
            fallback
        }
    }
}

/// A short, static description of a status code ("unknown status" for any other
/// number). Never NULL; the string lives as long as the program.
#[no_mangle]
pub extern "C" fn psm_status_string(status: u32) -> *const c_char {
    guard_value(
        "psm_status_string",
        c"internal error".as_ptr(),
        || match PsmStatus::from_code(status) {
            Some(s) => s.description().as_ptr(),
            None => c"unknown status".as_ptr(),
        },
    )
}

/// The message of the last failed call on this thread: which function, which argument
/// or field, the value and the allowed range. "" before any failure. Successful calls
/// leave it unchanged, so read it right after a status other than `PSM_OK`.
///
/// Never NULL. The pointer stays valid for the life of the calling thread; the text is
/// overwritten by the next failing call on the same thread. Thread-safe (per thread).
#[no_mangle]
pub extern "C" fn psm_last_error_message() -> *const c_char {
    guard_value("psm_last_error_message", c"".as_ptr(), || {
        LAST_ERROR
            .try_with(|cell| cell.as_ptr() as *const c_char)
            .unwrap_or(c"".as_ptr())
    })
}
