//! The FMI 3.0 Co-Simulation functions of the same binary: the same instances, call
//! layer, state machine and model as FMI 2.0 (`export`), behind the FMI 3.0 signatures
//! and types. The FMU is packed as FMI 3.0 by `build-fmu --fmi-version 3` with
//! [`crate::model_description::model_description_xml3`].
//!
//! Differences of FMI 3.0 handled here: one value-reference space with the independent
//! variable `time`; Enumerations through fmi3Get/SetInt64, the Integer outputs through
//! fmi3Get/SetInt32; `bool` Booleans; the start and stop time given to
//! fmi3EnterInitializationMode; fmi3DoStep reporting termination and the last
//! successful time itself. No event mode, no clocks, no input derivatives (FMI 3.0
//! Co-Simulation has none), and the capabilities the description declares false
//! return fmi3Error.

// The FMI function names are fixed by the standard.
#![allow(non_snake_case)]

use crate::export::*;
use crate::fmi2::{Status, FMI2_FALSE};
use crate::fmi3::*;
use crate::instance::Instance;
use crate::model_description::{instantiation_token, VR_TIME_FMI3};
use crate::variables::{by_value_reference, VarType, MODEL_IDENTIFIER};
use std::ffi::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// The FMI 3.0 name of a function named in FMI 2.0 terms (for messages).
pub fn fmi3_name(fmi2: &str) -> &str {
    match fmi2 {
        "fmi2GetReal" => "fmi3GetFloat64",
        "fmi2SetReal" => "fmi3SetFloat64",
        "fmi2GetInteger" => "fmi3GetInt32/Int64",
        "fmi2SetInteger" => "fmi3SetInt32/Int64",
        "fmi2GetBoolean" => "fmi3GetBoolean",
        "fmi2SetBoolean" => "fmi3SetBoolean",
        "fmi2GetString" => "fmi3GetString",
        "fmi2SetString" => "fmi3SetString",
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => "fmi3EnterInitializationMode",
        "fmi2ExitInitializationMode" => "fmi3ExitInitializationMode",
        "fmi2DoStep" => "fmi3DoStep",
        "fmi2Terminate" => "fmi3Terminate",
        "fmi2Reset" => "fmi3Reset",
        "fmi2SetDebugLogging" => "fmi3SetDebugLogging",
        "fmi2GetFMUstate" => "fmi3GetFMUState",
        "fmi2SetFMUstate" => "fmi3SetFMUState",
        "fmi2FreeFMUstate" => "fmi3FreeFMUState",
        "fmi2SerializedFMUstateSize" => "fmi3SerializedFMUStateSize",
        "fmi2SerializeFMUstate" => "fmi3SerializeFMUState",
        "fmi2DeSerializeFMUstate" => "fmi3DeserializeFMUState",
        other => other,
    }
}

fn status3(s: Status) -> c_int {
    s as c_int
}

/// Returns "3.0".
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// As fmi2SetDebugLogging.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> c_int {
    let on = if loggingOn { 1 } else { FMI2_FALSE };
    status3(unsafe { crate::export::fmi2SetDebugLogging(instance, on, nCategories, categories) })
}

/// Model Exchange is not provided: NULL.
#[no_mangle]
pub extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    _instanceEnvironment: fmi3InstanceEnvironment,
    _logMessage: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    ptr::null_mut()
}

/// Scheduled Execution is not provided: NULL.
#[no_mangle]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    _instanceEnvironment: fmi3InstanceEnvironment,
    _logMessage: Option<fmi3LogMessageCallback>,
    _clockUpdate: *mut std::ffi::c_void,
    _lockPreemption: *mut std::ffi::c_void,
    _unlockPreemption: *mut std::ffi::c_void,
) -> fmi3Instance {
    ptr::null_mut()
}

/// Creates a Co-Simulation instance, or returns NULL (logged) for a wrong token, an
/// empty name or event mode requested (the FMU has none).
///
/// # Safety
/// Non-NULL strings must be NUL-terminated.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    _nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: caller's contract.
        let name = unsafe { c_str(instanceName) };
        let refuse = |message: &str| {
            let who = name.unwrap_or(c"fmi3InstantiateCoSimulation");
            let logger = crate::logging::Logger::new_fmi3(logMessage, instanceEnvironment, who);
            logger.log(
                Status::Error,
                format_args!("fmi3InstantiateCoSimulation: {message}"),
            );
            ptr::null_mut()
        };
        let name = match name {
            Some(n) if !n.is_empty() => n,
            _ => return refuse("instanceName is NULL or empty"),
        };
        if eventModeUsed {
            return refuse(
                "eventModeUsed = true, but the FMU has no event mode (hasEventMode = false)",
            );
        }
        // SAFETY: caller's contract.
        match unsafe { c_str(instantiationToken) } {
            Some(t) if t.to_bytes() == instantiation_token().as_bytes() => {}
            Some(t) => {
                return refuse(&format!(
                    "instantiationToken {} does not match this binary's {} \
                     (modelDescription.xml from another build of {MODEL_IDENTIFIER}?)",
                    t.to_string_lossy(),
                    instantiation_token()
                ))
            }
            None => return refuse("instantiationToken is NULL"),
        }
        let instance = Instance::new_fmi3(name, logMessage, instanceEnvironment);
        Box::into_raw(Box::new(instance)) as fmi3Instance
    }));
    result.unwrap_or(ptr::null_mut())
}

/// # Safety
/// As fmi2FreeInstance.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    unsafe { crate::export::fmi2FreeInstance(instance) }
}

/// fmi2SetupExperiment and fmi2EnterInitializationMode in one.
///
/// # Safety
/// `instance` must be NULL or from fmi3InstantiateCoSimulation.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> c_int {
    status3(unsafe {
        with_instance(instance, "fmi3EnterInitializationMode", |i| {
            match i.setup_experiment(startTime, stopTimeDefined.then_some(stopTime)) {
                Status::Ok => i.enter_initialization_mode(),
                s => s,
            }
        })
    })
}

/// # Safety
/// `instance` must be NULL or from fmi3InstantiateCoSimulation.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> c_int {
    status3(unsafe { crate::export::fmi2ExitInitializationMode(instance) })
}

/// # Safety
/// `instance` must be NULL or from fmi3InstantiateCoSimulation.
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> c_int {
    status3(unsafe { crate::export::fmi2Terminate(instance) })
}

/// # Safety
/// `instance` must be NULL or from fmi3InstantiateCoSimulation.
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> c_int {
    status3(unsafe { crate::export::fmi2Reset(instance) })
}

/// No event mode (hasEventMode = false): fmi3Error.
///
/// # Safety
/// `instance` must be NULL or from fmi3InstantiateCoSimulation.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> c_int {
    status3(unsafe {
        with_instance(instance, "fmi3EnterEventMode", |i| {
            i.log_error(
                "fmi3EnterEventMode",
                "the FMU has no event mode (hasEventMode = false)",
            )
        })
    })
}

/// Only after event mode, which the FMU has not: fmi3Error.
///
/// # Safety
/// `instance` must be NULL or from fmi3InstantiateCoSimulation.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> c_int {
    status3(unsafe {
        with_instance(instance, "fmi3EnterStepMode", |i| {
            i.log_error(
                "fmi3EnterStepMode",
                "the FMU is in step mode after fmi3ExitInitializationMode (no event mode)",
            )
        })
    })
}

/// Checks `nValues == nvr` (every variable is a scalar).
fn scalar_counts(i: &Instance, function: &str, nvr: usize, n_values: usize) -> Result<(), Status> {
    if nvr == n_values {
        Ok(())
    } else {
        Err(i.log_error(
            function,
            &format!("nValues = {n_values} but nvr = {nvr}: every variable is a scalar"),
        ))
    }
}

/// The frame of every fmi3Get*: the instance, `nValues == nvr`, both arrays (NULL with
/// `nvr > 0`: fmi3Error), then `body` with the slices.
///
/// # Safety
/// `instance` must be NULL or live; `vr` and `values` NULL or `nvr` elements long.
#[inline(always)]
unsafe fn get3<T>(
    instance: fmi3Instance,
    function: &'static str,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*mut T, usize),
    body: impl FnOnce(&mut Instance, &[u32], &mut [T]) -> Status,
) -> c_int {
    status3(unsafe {
        with_instance(instance, function, |i| {
            if let Err(s) = scalar_counts(i, function, nvr, n_values) {
                return s;
            }
            match (slice(vr, nvr), slice_mut(values, nvr)) {
                (Some(vr), Some(values)) => body(i, vr, values),
                _ => null_array(i, function),
            }
        })
    })
}

/// The frame of every fmi3Set*, as [`get3`].
///
/// # Safety
/// As [`get3`].
#[inline(always)]
unsafe fn set3<T>(
    instance: fmi3Instance,
    function: &'static str,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*const T, usize),
    body: impl FnOnce(&mut Instance, &[u32], &[T]) -> Status,
) -> c_int {
    status3(unsafe {
        with_instance(instance, function, |i| {
            if let Err(s) = scalar_counts(i, function, nvr, n_values) {
                return s;
            }
            match (slice(vr, nvr), slice(values, nvr)) {
                (Some(vr), Some(values)) => body(i, vr, values),
                _ => null_array(i, function),
            }
        })
    })
}

/// # Safety
/// `vr` and `values` must be NULL or point to `nvr` / `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> c_int {
    let (vrs, values) = ((vr, nvr), (values, nValues));
    unsafe {
        get3(instance, "fmi3GetFloat64", vrs, values, |i, vr, values| {
            if !vr.contains(&VR_TIME_FMI3) {
                return i.get_real(vr, values);
            }
            for (r, out) in vr.iter().zip(values.iter_mut()) {
                if *r == VR_TIME_FMI3 {
                    *out = i.data.time;
                } else {
                    let s = i.get_real(std::slice::from_ref(r), std::slice::from_mut(out));
                    if s != Status::Ok {
                        return s;
                    }
                }
            }
            Status::Ok
        })
    }
}

/// # Safety
/// `vr` and `values` must be NULL or point to `nvr` / `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> c_int {
    const F: &str = "fmi3SetFloat64";
    unsafe {
        set3(
            instance,
            F,
            (vr, nvr),
            (values, nValues),
            |i, vr, values| {
                if vr.contains(&VR_TIME_FMI3) {
                    i.log_error(F, "'time' is the independent variable: it cannot be set")
                } else {
                    i.set_real(vr, values)
                }
            },
        )
    }
}

/// Refuses an Int32 access to an Enumeration or an Int64 access to anything else.
fn check_int_width(
    i: &Instance,
    function: &str,
    vr: &[u32],
    enumeration: bool,
) -> Result<(), Status> {
    for &r in vr {
        let is_enum =
            by_value_reference(r).is_some_and(|v| matches!(v.var_type, VarType::Enumeration(_)));
        if is_enum != enumeration
            && by_value_reference(r).is_some_and(|v| v.var_type.access_type() == VarType::Integer)
        {
            let name = by_value_reference(r).map_or("", |v| v.name);
            return Err(i.log_error(
                function,
                &format!(
                    "value reference {r} is '{name}', {}",
                    if is_enum {
                        "an Enumeration: use fmi3GetInt64/fmi3SetInt64"
                    } else {
                        "an Int32 variable: use fmi3GetInt32/fmi3SetInt32"
                    }
                ),
            ));
        }
    }
    Ok(())
}

macro_rules! int_getter {
    ($name:ident, $ty:ty, $enumeration:expr) => {
        /// # Safety
        /// `vr` and `values` must be NULL or point to `nvr` / `nValues` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *mut $ty,
            nValues: usize,
        ) -> c_int {
            const F: &str = stringify!($name);
            unsafe {
                get3(
                    instance,
                    F,
                    (vr, nvr),
                    (values, nValues),
                    |i, vr, values| {
                        if let Err(s) = check_int_width(i, F, vr, $enumeration) {
                            return s;
                        }
                        with_buffer(
                            values,
                            |x: i32| x as $ty,
                            |buffer| i.get_integer(vr, buffer),
                        )
                    },
                )
            }
        }
    };
}

macro_rules! int_setter {
    ($name:ident, $ty:ty, $enumeration:expr) => {
        /// # Safety
        /// `vr` and `values` must be NULL or point to `nvr` / `nValues` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *const $ty,
            nValues: usize,
        ) -> c_int {
            const F: &str = stringify!($name);
            unsafe {
                set3(
                    instance,
                    F,
                    (vr, nvr),
                    (values, nValues),
                    |i, vr, values| {
                        if let Err(s) = check_int_width(i, F, vr, $enumeration) {
                            return s;
                        }
                        // A value beyond i32 is no item: i32::MIN is refused as one.
                        with_converted(
                            values,
                            |&x| i32::try_from(x).unwrap_or(i32::MIN),
                            |buffer| i.set_integer(vr, buffer),
                        )
                    },
                )
            }
        }
    };
}

int_getter!(fmi3GetInt32, fmi3Int32, false);
int_getter!(fmi3GetInt64, fmi3Int64, true);
int_setter!(fmi3SetInt32, fmi3Int32, false);
int_setter!(fmi3SetInt64, fmi3Int64, true);

/// # Safety
/// `vr` and `values` must be NULL or point to `nvr` / `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> c_int {
    let (vrs, values) = ((vr, nvr), (values, nValues));
    unsafe {
        get3(instance, "fmi3GetBoolean", vrs, values, |i, vr, values| {
            with_buffer(
                values,
                |x| x != FMI2_FALSE,
                |buffer| i.get_boolean(vr, buffer),
            )
        })
    }
}

/// # Safety
/// `vr` and `values` must be NULL or point to `nvr` / `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> c_int {
    let (vrs, values) = ((vr, nvr), (values, nValues));
    unsafe {
        set3(instance, "fmi3SetBoolean", vrs, values, |i, vr, values| {
            with_converted(values, |&b| b as c_int, |buffer| i.set_boolean(vr, buffer))
        })
    }
}

/// # Safety
/// `vr` and `values` must be NULL or point to `nvr` / `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    nValues: usize,
) -> c_int {
    let (vrs, values) = ((vr, nvr), (values, nValues));
    unsafe { get3(instance, "fmi3GetString", vrs, values, Instance::get_string) }
}

/// # Safety
/// `vr` and `values` must be NULL or point to `nvr` / `nValues` elements; strings
/// NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3String,
    nValues: usize,
) -> c_int {
    let (vrs, values) = ((vr, nvr), (values, nValues));
    unsafe {
        set3(instance, "fmi3SetString", vrs, values, |i, vr, values| {
            with_converted(values, |p| c_str(*p), |strings| i.set_string(vr, strings))
        })
    }
}

/// Integrates the step; `terminateSimulation` is true after a discarded step, and
/// `lastSuccessfulTime` is the time reached.
///
/// # Safety
/// The output pointers must be NULL or writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> c_int {
    const F: &str = "fmi3DoStep";
    status3(unsafe {
        with_instance(instance, F, |i| {
            if eventHandlingNeeded.is_null()
                || terminateSimulation.is_null()
                || earlyReturn.is_null()
                || lastSuccessfulTime.is_null()
            {
                return i.log_error(F, "an output argument is NULL");
            }
            let s = i.do_step(currentCommunicationPoint, communicationStepSize);
            // SAFETY: checked non-NULL; writable by the caller's contract.
            *eventHandlingNeeded = false;
            *earlyReturn = false;
            *terminateSimulation = i.data.terminated;
            *lastSuccessfulTime = i.data.last_successful_time;
            s
        })
    })
}

macro_rules! forward {
    ($name:ident => $fmi2:ident ( $($arg:ident : $ty:ty),* )) => {
        /// As the FMI 2.0 function of the same purpose.
        ///
        /// # Safety
        /// As that function.
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, $($arg: $ty),*) -> c_int {
            status3(unsafe { crate::export::$fmi2(instance, $($arg),*) })
        }
    };
}

forward!(fmi3GetFMUState => fmi2GetFMUstate(state: *mut fmi3FMUState));
forward!(fmi3SetFMUState => fmi2SetFMUstate(state: fmi3FMUState));
forward!(fmi3FreeFMUState => fmi2FreeFMUstate(state: *mut fmi3FMUState));
forward!(fmi3SerializedFMUStateSize => fmi2SerializedFMUstateSize(state: fmi3FMUState, size: *mut usize));

/// # Safety
/// As fmi2SerializeFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> c_int {
    status3(unsafe {
        crate::export::fmi2SerializeFMUstate(instance, state, serializedState as *mut c_char, size)
    })
}

/// # Safety
/// As fmi2DeSerializeFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> c_int {
    status3(unsafe {
        crate::export::fmi2DeSerializeFMUstate(
            instance,
            serializedState as *const c_char,
            size,
            state,
        )
    })
}

// ---- what the FMU does not have ------------------------------------------------------

/// Get/Set of a type no variable has: fine for no variable, fmi3Error for any.
macro_rules! no_variables_of_type {
    ($get:ident, $set:ident, $ty:ty, $what:literal) => {
        /// No variable has this type: fmi3OK for nvr = 0, else fmi3Error.
        ///
        /// # Safety
        /// `instance` must be NULL or from fmi3InstantiateCoSimulation.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            _vr: *const fmi3ValueReference,
            nvr: usize,
            _values: *mut $ty,
            _nValues: usize,
        ) -> c_int {
            status3(unsafe { no_variable(instance, stringify!($get), nvr, $what) })
        }

        /// No variable has this type: fmi3OK for nvr = 0, else fmi3Error.
        ///
        /// # Safety
        /// `instance` must be NULL or from fmi3InstantiateCoSimulation.
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            _vr: *const fmi3ValueReference,
            nvr: usize,
            _values: *const $ty,
            _nValues: usize,
        ) -> c_int {
            status3(unsafe { no_variable(instance, stringify!($set), nvr, $what) })
        }
    };
}

/// # Safety
/// `instance` must be NULL or from fmi3InstantiateCoSimulation.
unsafe fn no_variable(
    instance: fmi3Instance,
    function: &'static str,
    nvr: usize,
    what: &str,
) -> Status {
    unsafe {
        with_instance(instance, function, |i| {
            if nvr == 0 {
                Status::Ok
            } else {
                i.log_error(function, &format!("no variable of this FMU is {what}"))
            }
        })
    }
}

no_variables_of_type!(fmi3GetFloat32, fmi3SetFloat32, f32, "a Float32");
no_variables_of_type!(fmi3GetInt8, fmi3SetInt8, i8, "an Int8");
no_variables_of_type!(fmi3GetUInt8, fmi3SetUInt8, u8, "a UInt8");
no_variables_of_type!(fmi3GetInt16, fmi3SetInt16, i16, "an Int16");
no_variables_of_type!(fmi3GetUInt16, fmi3SetUInt16, u16, "a UInt16");
no_variables_of_type!(fmi3GetUInt32, fmi3SetUInt32, u32, "a UInt32");
no_variables_of_type!(fmi3GetUInt64, fmi3SetUInt64, u64, "a UInt64");

/// A capability the description declares absent: fmi3Error with the reason.
macro_rules! not_provided {
    ($name:ident, $why:literal, ( $($arg:ident : $ty:ty),* )) => {
        /// Not provided (see the capability flags of modelDescription.xml): fmi3Error.
        ///
        /// # Safety
        /// `instance` must be NULL or from fmi3InstantiateCoSimulation.
        #[no_mangle]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, $($arg: $ty),*) -> c_int {
            $(let _ = $arg;)*
            status3(unsafe {
                with_instance(instance, stringify!($name), |i| {
                    i.log_error(stringify!($name), $why)
                })
            })
        }
    };
}

type Vrs = *const fmi3ValueReference;
type F64s = *mut fmi3Float64;
type U64s = *mut u64;
type Flag = *mut fmi3Boolean;

not_provided!(fmi3GetBinary, "no variable of this FMU is a Binary",
    (vr: Vrs, nvr: usize, sizes: *mut usize, values: *mut *const u8, n: usize));
not_provided!(fmi3SetBinary, "no variable of this FMU is a Binary",
    (vr: Vrs, nvr: usize, sizes: *const usize, values: *const *const u8, n: usize));
not_provided!(fmi3GetClock, "the FMU has no clocks", (vr: Vrs, nvr: usize, values: Flag));
not_provided!(fmi3SetClock, "the FMU has no clocks", (vr: Vrs, nvr: usize, values: *const fmi3Boolean));
not_provided!(fmi3GetNumberOfVariableDependencies,
    "variable dependencies are in modelDescription.xml only",
    (vr: fmi3ValueReference, n: *mut usize));
not_provided!(fmi3GetVariableDependencies,
    "variable dependencies are in modelDescription.xml only",
    (dependent: fmi3ValueReference, element: *mut usize, independents: *mut fmi3ValueReference,
     element_independents: *mut usize, kinds: *mut c_int, n: usize));
not_provided!(fmi3GetDirectionalDerivative, "not provided (providesDirectionalDerivatives = false)",
    (unknowns: Vrs, n_unknowns: usize, knowns: Vrs, n_knowns: usize, seed: *const f64,
     n_seed: usize, sensitivity: F64s, n_sensitivity: usize));
not_provided!(fmi3GetAdjointDerivative, "not provided (providesAdjointDerivatives = false)",
    (unknowns: Vrs, n_unknowns: usize, knowns: Vrs, n_knowns: usize, seed: *const f64,
     n_seed: usize, sensitivity: F64s, n_sensitivity: usize));
not_provided!(
    fmi3EnterConfigurationMode,
    "the FMU has no structural parameters",
    ()
);
not_provided!(
    fmi3ExitConfigurationMode,
    "the FMU has no structural parameters",
    ()
);
not_provided!(fmi3GetIntervalDecimal, "the FMU has no clocks",
    (vr: Vrs, nvr: usize, intervals: F64s, qualifiers: *mut c_int));
not_provided!(fmi3GetIntervalFraction, "the FMU has no clocks",
    (vr: Vrs, nvr: usize, counters: U64s, resolutions: U64s, qualifiers: *mut c_int));
not_provided!(fmi3GetShiftDecimal, "the FMU has no clocks", (vr: Vrs, nvr: usize, shifts: F64s));
not_provided!(fmi3GetShiftFraction, "the FMU has no clocks",
    (vr: Vrs, nvr: usize, counters: U64s, resolutions: U64s));
not_provided!(fmi3SetIntervalDecimal, "the FMU has no clocks",
    (vr: Vrs, nvr: usize, intervals: *const f64));
not_provided!(fmi3SetIntervalFraction, "the FMU has no clocks",
    (vr: Vrs, nvr: usize, counters: *const u64, resolutions: *const u64));
not_provided!(fmi3SetShiftDecimal, "the FMU has no clocks", (vr: Vrs, nvr: usize, shifts: *const f64));
not_provided!(fmi3SetShiftFraction, "the FMU has no clocks",
    (vr: Vrs, nvr: usize, counters: *const u64, resolutions: *const u64));
not_provided!(fmi3EvaluateDiscreteStates, "the FMU has no event mode", ());
not_provided!(fmi3UpdateDiscreteStates, "the FMU has no event mode",
    (update: Flag, terminate: Flag, nominals: Flag, values: Flag, defined: Flag, next: F64s));
not_provided!(
    fmi3EnterContinuousTimeMode,
    "Model Exchange is not provided",
    ()
);
not_provided!(fmi3CompletedIntegratorStep, "Model Exchange is not provided",
    (no_set: fmi3Boolean, enter_event: Flag, terminate: Flag));
not_provided!(fmi3SetTime, "Model Exchange is not provided (fmi3DoStep sets the time)", (time: f64));
not_provided!(fmi3SetContinuousStates, "Model Exchange is not provided", (x: *const f64, n: usize));
not_provided!(fmi3GetContinuousStateDerivatives, "Model Exchange is not provided", (dx: F64s, n: usize));
not_provided!(fmi3GetEventIndicators, "Model Exchange is not provided", (z: F64s, n: usize));
not_provided!(fmi3GetContinuousStates, "Model Exchange is not provided", (x: F64s, n: usize));
not_provided!(fmi3GetNominalsOfContinuousStates, "Model Exchange is not provided", (x: F64s, n: usize));
not_provided!(fmi3GetNumberOfEventIndicators, "Model Exchange is not provided", (n: *mut usize));
not_provided!(fmi3GetNumberOfContinuousStates, "Model Exchange is not provided", (n: *mut usize));
not_provided!(fmi3GetOutputDerivatives, "not provided (maxOutputDerivativeOrder = 0)",
    (vr: Vrs, nvr: usize, orders: *const i32, values: F64s, n: usize));
not_provided!(fmi3ActivateModelPartition, "Scheduled Execution is not provided",
    (clock: fmi3ValueReference, time: f64));
