//! The 34 exported functions of FMI 2.0 Co-Simulation (common API + CS API).
//!
//! Each one: catches panics (nothing unwinds into the master), checks the component and
//! every array pointer, converts to slices and calls [`Instance`]. A panic makes the
//! instance fatal and returns fmi2Fatal.

// The FMI function names are fixed by the standard.
#![allow(non_snake_case)]

use crate::fmi2::*;
use crate::instance::Instance;
use crate::logging::log_to;
use crate::model_description::guid;
use crate::snapshot::{deserialize, serialize, serialized_size, SavedState};
use crate::variables::MODEL_IDENTIFIER;
use std::any::Any;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

fn panic_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        format!("panic: {s}")
    } else if let Some(s) = payload.downcast_ref::<String>() {
        format!("panic: {s}")
    } else {
        "panic".to_string()
    }
}

/// Runs `f` on the instance behind `c` inside a panic boundary and applies the
/// error-state rule to the status it returns.
///
/// # Safety
/// `c` must be NULL or a pointer returned by fmi2Instantiate and not yet freed.
pub(crate) unsafe fn with_instance(
    c: fmi2Component,
    function: &'static str,
    f: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    // SAFETY: guaranteed by the caller (FMI: a component from fmi2Instantiate).
    let instance = unsafe { &mut *(c as *mut Instance) };
    if !instance.is_valid() {
        return Status::Error;
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut *instance))) {
        Ok(status) => instance.finish(status),
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| instance.fatal(function, &text)));
            Status::Fatal
        }
    }
}

/// `(ptr, n)` as a slice; `None` when `n > 0` and `ptr` is NULL.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` valid elements.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        None
    } else {
        // SAFETY: non-NULL and, by the caller's contract, n valid elements.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// Mutable variant of [`slice`].
///
/// # Safety
/// A non-NULL `ptr` must point to `n` valid, writable elements.
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        None
    } else {
        // SAFETY: as for `slice`.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

pub(crate) fn null_array(instance: &Instance, function: &str) -> Status {
    instance.log_error(function, "NULL array with nvr > 0")
}
/// Values converted for the instance (FMI 3.0 types to FMI 2.0 ones, C strings to `CStr`s) go through a stack
/// buffer of this many (more than the FMU has variables); a longer call, which repeats
/// value references, takes a heap buffer.
pub(crate) const STACK_VALUES: usize = 64;

/// Calls `body` with `values` converted by `convert`, without allocating for a call of
/// up to [`STACK_VALUES`] values (the instance checks all before it sets any).
pub(crate) fn with_converted<S, T: Copy + Default, R>(
    values: &[S],
    convert: impl Fn(&S) -> T,
    body: impl FnOnce(&[T]) -> R,
) -> R {
    if values.len() <= STACK_VALUES {
        let mut buffer = [T::default(); STACK_VALUES];
        for (out, value) in buffer.iter_mut().zip(values) {
            *out = convert(value);
        }
        body(&buffer[..values.len()])
    } else {
        let buffer: Vec<T> = values.iter().map(convert).collect();
        body(&buffer)
    }
}

/// Calls `body` with a zeroed buffer of `n` values, then, if it returns `Ok`, writes
/// them to `values` converted by `convert`; no allocation up to [`STACK_VALUES`].
pub(crate) fn with_buffer<S, T: Copy + Default>(
    values: &mut [S],
    convert: impl Fn(T) -> S,
    body: impl FnOnce(&mut [T]) -> Status,
) -> Status {
    let mut stack = [T::default(); STACK_VALUES];
    let mut heap = Vec::new();
    let buffer = if values.len() <= STACK_VALUES {
        &mut stack[..values.len()]
    } else {
        heap.resize(values.len(), T::default());
        &mut heap[..]
    };
    let s = body(buffer);
    if s == Status::Ok {
        for (out, &x) in values.iter_mut().zip(buffer.iter()) {
            *out = convert(x);
        }
    }
    s
}

/// C string or None for NULL.
///
/// # Safety
/// A non-NULL `p` must be a NUL-terminated string.
pub(crate) unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    if p.is_null() {
        None
    } else {
        // SAFETY: caller's contract.
        Some(unsafe { CStr::from_ptr(p) })
    }
}

// ---- platform and version ---------------------------------------------------------

/// Returns "default": the FMI 2.0 standard types (`fmi2TypesPlatform.h`).
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// Returns "2.0".
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

// ---- creation and destruction -----------------------------------------------------

/// Creates an instance, or returns NULL (logged when a logger is given) for a wrong
/// GUID, fmuType ModelExchange, a NULL/empty instance name or NULL callbacks.
///
/// # Safety
/// Non-NULL string arguments must be NUL-terminated; `functions` must be NULL or point
/// to a valid `fmi2CallbackFunctions` (read only during this call).
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: std::ffi::c_int,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    _loggingOn: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return ptr::null_mut();
        }
        // SAFETY: non-NULL, valid for this call by the caller's contract; copied.
        let (logger, env) = unsafe { ((*functions).logger, (*functions).component_environment) };
        // SAFETY: caller's contract for the strings.
        let name = unsafe { c_str(instanceName) };
        let refuse = |message: &str| {
            let who = name.unwrap_or(c"fmi2Instantiate");
            log_to(logger, env, who, Status::Error, "logStatusError", message);
            ptr::null_mut()
        };
        let name = match name {
            Some(n) if !n.is_empty() => n,
            _ => return refuse("fmi2Instantiate: instanceName is NULL or empty"),
        };
        if fmuType != FMI2_CO_SIMULATION {
            return refuse(&format!(
                "fmi2Instantiate: fmuType = {fmuType}, but {MODEL_IDENTIFIER} supports only \
                 Co-Simulation (fmi2CoSimulation = 1)"
            ));
        }
        // SAFETY: caller's contract.
        match unsafe { c_str(fmuGUID) } {
            Some(g) if g.to_bytes() == guid().as_bytes() => {}
            Some(g) => {
                return refuse(&format!(
                    "fmi2Instantiate: GUID {} does not match this binary's {} \
                     (modelDescription.xml from another build?)",
                    g.to_string_lossy(),
                    guid()
                ))
            }
            None => return refuse("fmi2Instantiate: fmuGUID is NULL"),
        }
        // loggingOn is not used: see Logger::new (quiet by default, errors always).
        let instance = Instance::new(name, logger, env);
        Box::into_raw(Box::new(instance)) as fmi2Component
    }));
    result.unwrap_or(ptr::null_mut())
}

/// Frees an instance; NULL is a no-op.
///
/// # Safety
/// `c` must be NULL or an instance from fmi2Instantiate not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: caller's contract: c came from Box::into_raw in fmi2Instantiate.
        let mut instance = unsafe { Box::from_raw(c as *mut Instance) };
        if instance.is_valid() {
            instance.invalidate();
            drop(instance);
        } else {
            // Not ours (or freed twice): do not free what we cannot vouch for.
            std::mem::forget(instance);
        }
    }));
}

/// Enables or disables debug logging; `nCategories = 0` means all categories.
///
/// # Safety
/// `c` as for every function; `categories` must hold `nCategories` C strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> Status {
    unsafe {
        with_instance(c, "fmi2SetDebugLogging", |i| {
            let Some(list) = slice(categories, nCategories) else {
                return i.log_error(
                    "fmi2SetDebugLogging",
                    "NULL categories with nCategories > 0",
                );
            };
            let names: Vec<Option<&CStr>> = list.iter().map(|p| c_str(*p)).collect();
            i.set_debug_logging(loggingOn != FMI2_FALSE, &names)
        })
    }
}

// ---- life cycle ---------------------------------------------------------------------

/// Sets the start time and, if defined, the stop time (DoStep past it is an error).
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> Status {
    unsafe {
        with_instance(c, "fmi2SetupExperiment", |i| {
            i.setup_experiment(
                startTime,
                (stopTimeDefined != FMI2_FALSE).then_some(stopTime),
            )
        })
    }
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> Status {
    unsafe {
        with_instance(c, "fmi2EnterInitializationMode", |i| {
            i.enter_initialization_mode()
        })
    }
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> Status {
    unsafe {
        with_instance(c, "fmi2ExitInitializationMode", |i| {
            i.exit_initialization_mode()
        })
    }
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> Status {
    unsafe { with_instance(c, "fmi2Terminate", |i| i.terminate()) }
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> Status {
    unsafe { with_instance(c, "fmi2Reset", |i| i.reset()) }
}

// ---- Get / Set ----------------------------------------------------------------------

macro_rules! getter {
    ($name:ident, $ty:ty, $method:ident) => {
        /// # Safety
        /// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $ty,
        ) -> Status {
            unsafe {
                with_instance(c, stringify!($name), |i| {
                    match (slice(vr, nvr), slice_mut(value, nvr)) {
                        (Some(vr), Some(value)) => i.$method(vr, value),
                        _ => null_array(i, stringify!($name)),
                    }
                })
            }
        }
    };
}

macro_rules! setter {
    ($name:ident, $ty:ty, $method:ident) => {
        /// # Safety
        /// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $ty,
        ) -> Status {
            unsafe {
                with_instance(c, stringify!($name), |i| {
                    match (slice(vr, nvr), slice(value, nvr)) {
                        (Some(vr), Some(value)) => i.$method(vr, value),
                        _ => null_array(i, stringify!($name)),
                    }
                })
            }
        }
    };
}

getter!(fmi2GetReal, fmi2Real, get_real);
getter!(fmi2GetInteger, fmi2Integer, get_integer);
getter!(fmi2GetBoolean, fmi2Boolean, get_boolean);
getter!(fmi2GetString, fmi2String, get_string);
setter!(fmi2SetReal, fmi2Real, set_real);
setter!(fmi2SetInteger, fmi2Integer, set_integer);
setter!(fmi2SetBoolean, fmi2Boolean, set_boolean);

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements, each
/// string NULL or NUL-terminated (copied, not kept).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> Status {
    unsafe {
        with_instance(c, "fmi2SetString", |i| {
            match (slice(vr, nvr), slice(value, nvr)) {
                (Some(vr), Some(value)) => {
                    with_converted(value, |p| c_str(*p), |strings| i.set_string(vr, strings))
                }
                _ => null_array(i, "fmi2SetString"),
            }
        })
    }
}

// ---- FMU state ------------------------------------------------------------------------

/// # Safety
/// `state` must be NULL or a state from fmi2GetFMUstate/fmi2DeSerializeFMUstate of this
/// FMU that has not been freed.
unsafe fn saved<'a>(state: fmi2FMUstate) -> Option<&'a mut SavedState> {
    if state.is_null() {
        return None;
    }
    // SAFETY: caller's contract.
    let s = unsafe { &mut *(state as *mut SavedState) };
    s.is_valid().then_some(s)
}

/// Copies the instance's state into `*FMUstate` (allocated when `*FMUstate` is NULL).
///
/// # Safety
/// `c` must be NULL or a live instance; `FMUstate` must be a valid pointer whose target
/// is NULL or a live state of this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> Status {
    unsafe {
        with_instance(c, "fmi2GetFMUstate", |i| {
            if let Err(s) = i.check_get_state() {
                return s;
            }
            if FMUstate.is_null() {
                return i.log_error("fmi2GetFMUstate", "FMUstate is NULL");
            }
            if (*FMUstate).is_null() {
                *FMUstate =
                    Box::into_raw(Box::new(SavedState::new(i.data.clone()))) as fmi2FMUstate;
                return Status::Ok;
            }
            match saved(*FMUstate) {
                Some(s) => {
                    s.data = i.data.clone();
                    Status::Ok
                }
                None => i.log_error("fmi2GetFMUstate", "*FMUstate is not a state of this FMU"),
            }
        })
    }
}

/// Restores a state taken by fmi2GetFMUstate (mode, time, every value).
///
/// # Safety
/// `c` must be NULL or a live instance; `FMUstate` a live state of this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> Status {
    unsafe {
        with_instance(c, "fmi2SetFMUstate", |i| {
            if let Err(s) = i.check_state_call("fmi2SetFMUstate") {
                return s;
            }
            match saved(FMUstate) {
                Some(s) => {
                    i.restore(&s.data);
                    Status::Ok
                }
                None => i.log_error(
                    "fmi2SetFMUstate",
                    "FMUstate is NULL or not a state of this FMU",
                ),
            }
        })
    }
}

/// Frees `*FMUstate` and sets it to NULL; a NULL state is a no-op.
///
/// # Safety
/// `c` must be NULL or a live instance; `FMUstate` NULL or a valid pointer to NULL or a
/// live state of this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> Status {
    unsafe {
        with_instance(c, "fmi2FreeFMUstate", |i| {
            if let Err(s) = i.check_state_call("fmi2FreeFMUstate") {
                return s;
            }
            if FMUstate.is_null() || (*FMUstate).is_null() {
                return Status::Ok;
            }
            match saved(*FMUstate) {
                Some(s) => {
                    s.invalidate();
                    drop(Box::from_raw(s as *mut SavedState));
                    *FMUstate = ptr::null_mut();
                    Status::Ok
                }
                None => i.log_error("fmi2FreeFMUstate", "*FMUstate is not a state of this FMU"),
            }
        })
    }
}

/// # Safety
/// `c` must be NULL or a live instance; `FMUstate` a live state; `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    unsafe {
        with_instance(c, F, |i| {
            if let Err(s) = i.check_state_call(F) {
                return s;
            }
            match (saved(FMUstate), size.is_null()) {
                (Some(s), false) => {
                    *size = serialized_size(&s.data);
                    Status::Ok
                }
                _ => i.log_error(F, "FMUstate is not a state of this FMU, or size is NULL"),
            }
        })
    }
}

/// Writes the state into `serializedState` (`size` must be at least
/// fmi2SerializedFMUstateSize).
///
/// # Safety
/// `c` must be NULL or a live instance; `FMUstate` a live state; `serializedState`
/// writable for `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> Status {
    const F: &str = "fmi2SerializeFMUstate";
    unsafe {
        with_instance(c, F, |i| {
            if let Err(s) = i.check_state_call(F) {
                return s;
            }
            let Some(s) = saved(FMUstate) else {
                return i.log_error(F, "FMUstate is NULL or not a state of this FMU");
            };
            let bytes = serialize(&s.data);
            if size < bytes.len() {
                return i.log_error(
                    F,
                    &format!(
                        "size = {size} is smaller than the {} bytes needed",
                        bytes.len()
                    ),
                );
            }
            match slice_mut(serializedState as *mut u8, bytes.len()) {
                Some(out) => {
                    out.copy_from_slice(&bytes);
                    Status::Ok
                }
                None => i.log_error(F, "serializedState is NULL"),
            }
        })
    }
}

/// Reads a serialized state into a new state object stored in `*FMUstate`.
///
/// # Safety
/// `c` must be NULL or a live instance; `serializedState` readable for `size` bytes;
/// `FMUstate` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    unsafe {
        with_instance(c, F, |i| {
            if let Err(s) = i.check_state_call(F) {
                return s;
            }
            if FMUstate.is_null() {
                return i.log_error(F, "FMUstate is NULL");
            }
            let Some(bytes) = slice(serializedState as *const u8, size) else {
                return i.log_error(F, "serializedState is NULL");
            };
            match deserialize(bytes) {
                Ok(data) => {
                    *FMUstate = Box::into_raw(Box::new(SavedState::new(data))) as fmi2FMUstate;
                    Status::Ok
                }
                Err(e) => i.log_error(F, &format!("invalid serialized state: {e}")),
            }
        })
    }
}

// ---- not provided (capability flags false) ----------------------------------------------

/// Not provided (providesDirectionalDerivative = false): fmi2Error.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    unsafe {
        with_instance(c, F, |i| {
            i.unsupported(
                F,
                crate::mode::allowed::DERIVATIVES,
                "not provided (providesDirectionalDerivative = false)",
            )
        })
    }
}

/// First derivatives of Real inputs for the next step (canInterpolateInputs = true).
///
/// # Safety
/// `c` must be NULL or a live instance; `vr`, `order` and `value` must hold `nvr`
/// elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    unsafe {
        with_instance(c, F, |i| {
            match (slice(vr, nvr), slice(order, nvr), slice(value, nvr)) {
                (Some(vr), Some(order), Some(value)) => {
                    i.set_real_input_derivatives(vr, order, value)
                }
                _ => null_array(i, F),
            }
        })
    }
}

/// Not provided (maxOutputDerivativeOrder = 0): fmi2Error.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    unsafe {
        with_instance(c, F, |i| {
            i.unsupported(
                F,
                crate::mode::allowed::GET,
                "not provided (maxOutputDerivativeOrder = 0)",
            )
        })
    }
}

// ---- Co-Simulation --------------------------------------------------------------------

/// Advances from `currentCommunicationPoint` by `communicationStepSize`, integrating the
/// mass with the inputs held; outputs are at the step's end.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> Status {
    unsafe {
        with_instance(c, "fmi2DoStep", |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

/// No asynchronous step exists: fmi2Error.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> Status {
    unsafe { with_instance(c, "fmi2CancelStep", |i| i.cancel_step()) }
}

/// No status kind applies to a synchronous FMU: fmi2Discard.
///
/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut std::ffi::c_int,
) -> Status {
    let _ = value;
    unsafe { with_instance(c, "fmi2GetStatus", |i| i.get_status("fmi2GetStatus", s)) }
}

/// fmi2LastSuccessfulTime: the end of the last successful step (start of a discarded one).
///
/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> Status {
    unsafe {
        with_instance(c, "fmi2GetRealStatus", |i| match value.as_mut() {
            Some(v) => i.get_real_status(s, v),
            None => i.log_error("fmi2GetRealStatus", "value is NULL"),
        })
    }
}

/// No Integer status kind exists: fmi2Discard.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> Status {
    unsafe {
        with_instance(c, "fmi2GetIntegerStatus", |i| {
            i.get_status("fmi2GetIntegerStatus", s)
        })
    }
}

/// fmi2Terminated: true after a discarded step (the FMU asks the master to stop).
///
/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> Status {
    unsafe {
        with_instance(c, "fmi2GetBooleanStatus", |i| match value.as_mut() {
            Some(v) => i.get_boolean_status(s, v),
            None => i.log_error("fmi2GetBooleanStatus", "value is NULL"),
        })
    }
}

/// fmi2PendingStatus does not apply (no asynchronous step): fmi2Discard.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> Status {
    unsafe {
        with_instance(c, "fmi2GetStringStatus", |i| {
            i.get_status("fmi2GetStringStatus", s)
        })
    }
}

/// Names of the 34 FMI 2.0 CS functions this file exports (fmi2Functions.h), for tools;
/// `test_binary_exports_all_34_functions` (pytest) checks the binary's symbols.
pub const EXPORTED_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::*;

    fn callbacks() -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: ptr::null_mut(),
        }
    }

    fn instantiate(cb: &fmi2CallbackFunctions) -> fmi2Component {
        let g = std::ffi::CString::new(guid()).unwrap();
        unsafe {
            fmi2Instantiate(
                c"a".as_ptr(),
                FMI2_CO_SIMULATION,
                g.as_ptr(),
                ptr::null(),
                cb,
                0,
                0,
            )
        }
    }

    #[test]
    fn conversion_buffers_give_every_value_on_the_stack_and_beyond_it() {
        for n in [0, 1, STACK_VALUES, STACK_VALUES + 1, 3 * STACK_VALUES] {
            let input: Vec<i64> = (0..n as i64).map(|k| k * 7 - 3).collect();
            let seen = with_converted(&input, |&x| x as i32, |b: &[i32]| b.to_vec());
            assert_eq!(seen, input.iter().map(|&x| x as i32).collect::<Vec<_>>());

            let mut out = vec![false; n];
            let s = with_buffer(
                &mut out,
                |x: i32| x % 2 == 1,
                |b| {
                    for (k, x) in b.iter_mut().enumerate() {
                        *x = k as i32;
                    }
                    Status::Ok
                },
            );
            assert_eq!(s, Status::Ok);
            assert!(out.iter().enumerate().all(|(k, &b)| b == (k % 2 == 1)));
            // A failed read leaves the caller's values untouched.
            let mut kept = vec![true; n];
            let s = with_buffer(&mut kept, |x: i32| x != 0, |_| Status::Error);
            assert_eq!(s, Status::Error);
            assert!(kept.iter().all(|&b| b));
        }
    }

    #[test]
    fn instantiate_refuses_bad_arguments() {
        let cb = callbacks();
        let g = std::ffi::CString::new(guid()).unwrap();
        unsafe {
            let wrong = fmi2Instantiate(c"a".as_ptr(), 1, c"{x}".as_ptr(), ptr::null(), &cb, 0, 0);
            assert!(wrong.is_null());
            let me = fmi2Instantiate(c"a".as_ptr(), 0, g.as_ptr(), ptr::null(), &cb, 0, 0);
            assert!(me.is_null());
            let no_name = fmi2Instantiate(ptr::null(), 1, g.as_ptr(), ptr::null(), &cb, 0, 0);
            assert!(no_name.is_null());
            let empty = fmi2Instantiate(c"".as_ptr(), 1, g.as_ptr(), ptr::null(), &cb, 0, 0);
            assert!(empty.is_null());
            let no_cb =
                fmi2Instantiate(c"a".as_ptr(), 1, g.as_ptr(), ptr::null(), ptr::null(), 0, 0);
            assert!(no_cb.is_null());
            let no_guid = fmi2Instantiate(c"a".as_ptr(), 1, ptr::null(), ptr::null(), &cb, 0, 0);
            assert!(no_guid.is_null());
            fmi2FreeInstance(ptr::null_mut());
        }
    }

    #[test]
    fn null_pointers_are_errors_and_nvr_zero_is_ok() {
        let cb = callbacks();
        let c = instantiate(&cb);
        assert!(!c.is_null());
        unsafe {
            assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
            assert_eq!(fmi2GetReal(c, ptr::null(), 0, ptr::null_mut()), Status::Ok);
            assert_eq!(
                fmi2GetReal(c, ptr::null(), 1, ptr::null_mut()),
                Status::Error
            );
            // The error put the instance in the error state: Reset recovers it.
            assert_eq!(fmi2EnterInitializationMode(c), Status::Error);
            assert_eq!(fmi2Reset(c), Status::Ok);
            assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
            assert_eq!(
                fmi2GetReal(ptr::null_mut(), ptr::null(), 0, ptr::null_mut()),
                Status::Error
            );
            assert_eq!(fmi2DoStep(ptr::null_mut(), 0.0, 1.0, 0), Status::Error);
            fmi2FreeInstance(c);
        }
    }

    #[test]
    fn fmu_state_get_set_and_serialize() {
        let cb = callbacks();
        let c = instantiate(&cb);
        unsafe {
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            assert_eq!(fmi2DoStep(c, 0.0, 60.0, 0), Status::Ok);
            let mut state: fmi2FMUstate = ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut state), Status::Ok);
            let vr = [VR_MASS];
            let mut m1 = [0.0];
            assert_eq!(fmi2DoStep(c, 60.0, 60.0, 0), Status::Ok);
            fmi2GetReal(c, vr.as_ptr(), 1, m1.as_mut_ptr());
            let mut size = 0usize;
            assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), Status::Ok);
            let mut bytes = vec![0 as fmi2Byte; size];
            assert_eq!(
                fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
                Status::Ok
            );
            assert_eq!(
                fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size - 1),
                Status::Error
            );
            fmi2Reset(c);
            let mut copy: fmi2FMUstate = ptr::null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut copy),
                Status::Ok
            );
            assert_eq!(fmi2SetFMUstate(c, copy), Status::Ok);
            // Back at t = 60 s: the same step gives the same mass, bit for bit.
            assert_eq!(fmi2DoStep(c, 60.0, 60.0, 0), Status::Ok);
            let mut m2 = [0.0];
            fmi2GetReal(c, vr.as_ptr(), 1, m2.as_mut_ptr());
            assert_eq!(m1, m2);
            assert_eq!(fmi2FreeFMUstate(c, &mut state), Status::Ok);
            assert!(state.is_null());
            assert_eq!(fmi2FreeFMUstate(c, &mut copy), Status::Ok);
            assert_eq!(fmi2FreeFMUstate(c, &mut copy), Status::Ok);
            fmi2FreeInstance(c);
        }
    }

    #[test]
    fn a_panic_becomes_fatal() {
        let cb = callbacks();
        let c = instantiate(&cb);
        unsafe {
            let s = with_instance(c, "test", |_| panic!("boom"));
            assert_eq!(s, Status::Fatal);
            // A fatal instance accepts nothing but FreeInstance.
            assert_eq!(fmi2Reset(c), Status::Error);
            fmi2FreeInstance(c);
        }
    }

    #[test]
    fn version_strings() {
        unsafe {
            assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
            assert_eq!(
                CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
                "default"
            );
        }
    }
}
