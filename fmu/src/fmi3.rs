//! The project's own Rust declarations of the FMI 3.0 C types used by this FMU
//! (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`).

#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float64 = f64;
pub type fmi3Int32 = i32;
pub type fmi3Int64 = i64;
/// C99 `bool`.
pub type fmi3Boolean = bool;
pub type fmi3String = *const c_char;
pub type fmi3Byte = u8;

/// `fmi3LogMessageCallback`: not variadic, and the message is plain text.
pub type fmi3LogMessageCallback =
    unsafe extern "C" fn(fmi3InstanceEnvironment, std::ffi::c_int, fmi3String, fmi3String);
/// `fmi3IntermediateUpdateCallback` (not used: no intermediate updates).
pub type fmi3IntermediateUpdateCallback = *mut c_void;
