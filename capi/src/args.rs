//! Checks on what C passes in: pointers (NULL, alignment, array size), strings, 0/1
//! flags and enum values. Each failure names the parameter.

use super::status::Failure;
use std::ffi::{c_char, CStr};

/// A shared reference from a C pointer that must not be NULL.
///
/// # Safety
/// A non-NULL `ptr` must point to a valid `T` that outlives `'a` and is not written
/// during the call.
#[inline]
pub unsafe fn input<'a, T>(ptr: *const T, name: &str) -> Result<&'a T, Failure> {
    if ptr.is_null() {
        return Err(Failure::null(name));
    }
    if !ptr.is_aligned() {
        return Err(Failure::argument(format!(
            "{name} is not aligned for its type"
        )));
    }
    // SAFETY: non-NULL and aligned; validity is the caller's contract.
    Ok(unsafe { &*ptr })
}

/// Checks an output pointer (non-NULL, aligned); the value is written only on success.
#[inline]
pub fn output<T>(ptr: *mut T, name: &str) -> Result<*mut T, Failure> {
    if ptr.is_null() {
        return Err(Failure::null(name));
    }
    if !ptr.is_aligned() {
        return Err(Failure::argument(format!(
            "{name} is not aligned for its type"
        )));
    }
    Ok(ptr)
}

/// Checks an array pointer of `count` elements: non-NULL, aligned and of a size Rust
/// can address.
#[inline]
pub fn array<T>(ptr: *const T, count: usize, name: &str) -> Result<*const T, Failure> {
    if count == 0 {
        // (NULL, 0) is an empty array in C; a dangling, aligned pointer is Rust's.
        return Ok(std::ptr::NonNull::<T>::dangling().as_ptr());
    }
    if ptr.is_null() {
        return Err(Failure::null(name));
    }
    if !ptr.is_aligned() {
        return Err(Failure::argument(format!(
            "{name} is not aligned for its type"
        )));
    }
    check_count::<T>(count, name)?;
    Ok(ptr)
}

/// `array` for an output array.
#[inline]
pub fn array_mut<T>(ptr: *mut T, count: usize, name: &str) -> Result<*mut T, Failure> {
    array(ptr as *const T, count, name).map(|p| p as *mut T)
}

/// An optional array: NULL means "not given"; otherwise checked like `array`.
#[inline]
pub fn optional_array<T>(
    ptr: *const T,
    count: usize,
    name: &str,
) -> Result<Option<*const T>, Failure> {
    if ptr.is_null() {
        Ok(None)
    } else {
        array(ptr, count, name).map(Some)
    }
}

/// `optional_array` for an output array.
#[inline]
pub fn optional_array_mut<T>(
    ptr: *mut T,
    count: usize,
    name: &str,
) -> Result<Option<*mut T>, Failure> {
    optional_array(ptr as *const T, count, name).map(|p| p.map(|p| p as *mut T))
}

fn check_count<T>(count: usize, name: &str) -> Result<(), Failure> {
    let size = std::mem::size_of::<T>().max(1);
    if count > isize::MAX as usize / size {
        return Err(Failure::argument(format!(
            "count = {count} is too large for {name}"
        )));
    }
    Ok(())
}

/// A UTF-8 string from a NUL-terminated C string.
///
/// # Safety
/// A non-NULL `ptr` must point to a NUL-terminated string that outlives `'a`.
#[inline]
pub unsafe fn string<'a>(ptr: *const c_char, name: &str) -> Result<&'a str, Failure> {
    if ptr.is_null() {
        return Err(Failure::null(name));
    }
    // SAFETY: non-NULL; NUL termination and lifetime are the caller's contract.
    let c = unsafe { CStr::from_ptr(ptr) };
    c.to_str()
        .map_err(|_| Failure::argument(format!("{name} is not valid UTF-8")))
}

/// A 0/1 flag.
#[inline]
pub fn flag(value: u32, name: &str) -> Result<bool, Failure> {
    match value {
        0 => Ok(false),
        1 => Ok(true),
        other => Err(Failure::argument(format!(
            "{name} = {other} is invalid (allowed: 0 or 1)"
        ))),
    }
}

/// A finite value within `[min, max]`.
#[inline]
pub fn in_range(
    field: &str,
    value: f64,
    min: f64,
    max: f64,
    allowed: &str,
) -> Result<f64, Failure> {
    if value.is_finite() && value >= min && value <= max {
        Ok(value)
    } else {
        Err(Failure::out_of_range(field, value, allowed))
    }
}

/// A finite value within `(0, max]`.
#[inline]
pub fn positive(field: &str, value: f64, max: f64, allowed: &str) -> Result<f64, Failure> {
    if value.is_finite() && value > 0.0 && value <= max {
        Ok(value)
    } else {
        Err(Failure::out_of_range(field, value, allowed))
    }
}
