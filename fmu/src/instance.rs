//! One FMU instance: the FMI 2.0 Co-Simulation state machine, the variable values,
//! Get/Set dispatch through the variable table, the mass integration of fmi2DoStep,
//! FMU-state snapshots and their serialisation. Safe Rust: `export` turns the C
//! pointers into slices and calls these methods.

use crate::fmi2::*;
use crate::model;
use crate::variables::*;
use psmodel::error::MessageValue;
use psmodel::integration::integrate_mass;
use psmodel::{evaluate, Aircraft, AircraftDatabase};
use std::ffi::{c_int, CStr, CString};

/// The states of FMI 2.0 section 4.2.4 (synchronous DoStep: no stepInProgress or
/// stepCanceled). Each is one bit so that a function's allowed states are a mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Mode {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    StepFailed = 8,
    Terminated = 16,
    Error = 32,
    Fatal = 64,
}

impl Mode {
    const ALL: [Mode; 7] = [
        Mode::Instantiated,
        Mode::InitializationMode,
        Mode::StepComplete,
        Mode::StepFailed,
        Mode::Terminated,
        Mode::Error,
        Mode::Fatal,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::InitializationMode => "InitializationMode",
            Mode::StepComplete => "StepComplete",
            Mode::StepFailed => "StepFailed",
            Mode::Terminated => "Terminated",
            Mode::Error => "Error",
            Mode::Fatal => "Fatal",
        }
    }

    fn from_code(code: u8) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| *m as u8 == code)
    }
}

/// Allowed-state masks, one per function (FMI 2.0 section 4.2.4 table).
pub mod allowed {
    use super::Mode::*;
    const fn m(modes: &[super::Mode]) -> u8 {
        let mut mask = 0;
        let mut i = 0;
        while i < modes.len() {
            mask |= modes[i] as u8;
            i += 1;
        }
        mask
    }
    pub const SETUP_EXPERIMENT: u8 = m(&[Instantiated]);
    pub const ENTER_INITIALIZATION: u8 = m(&[Instantiated]);
    pub const EXIT_INITIALIZATION: u8 = m(&[InitializationMode]);
    pub const DO_STEP: u8 = m(&[StepComplete]);
    pub const TERMINATE: u8 = m(&[StepComplete, StepFailed]);
    pub const RESET: u8 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const GET: u8 = m(&[
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const SET: u8 = m(&[Instantiated, InitializationMode, StepComplete]);
    pub const GET_FMU_STATE: u8 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
    ]);
    pub const FMU_STATE: u8 = RESET;
    pub const DEBUG_LOGGING: u8 = RESET;
    pub const STATUS: u8 = m(&[StepComplete, StepFailed, Terminated]);
    pub const DERIVATIVES: u8 = m(&[InitializationMode, StepComplete]);
    pub const CANCEL_STEP: u8 = m(&[StepComplete, StepFailed]);
}

/// Everything an FMU state snapshot holds (and Reset restores): mode, time, all values.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelData {
    pub mode: Mode,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The communication point the next fmi2DoStep must start at.
    pub time: f64,
    pub last_successful_time: f64,
    /// Set when a DoStep was discarded: the FMU asks the master to stop.
    pub terminated: bool,
    /// The outputs are f(inputs, mass, parameters) for the current values.
    pub outputs_current: bool,
    pub aircraft: &'static Aircraft,
    pub real: [f64; N_VARIABLES],
    pub integer: [i32; N_VARIABLES],
    pub boolean: [bool; N_VARIABLES],
    /// First time derivatives of the Real inputs (fmi2SetRealInputDerivatives, order
    /// 1), valid for the next fmi2DoStep only.
    pub input_derivatives: [f64; N_VARIABLES],
}

/// The aircraft of the `aircraft_type` start value.
fn default_aircraft() -> &'static Aircraft {
    let code = match by_value_reference(VR_AIRCRAFT_TYPE).map(|v| v.start) {
        Some(Start::String(s)) => s,
        _ => "A320",
    };
    AircraftDatabase::embedded()
        .get(code)
        .expect("the default aircraft_type is in the embedded database (tested)")
}

impl ModelData {
    /// The values right after fmi2Instantiate: every variable at its start value.
    pub fn initial() -> ModelData {
        let mut d = ModelData {
            mode: Mode::Instantiated,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            terminated: false,
            outputs_current: false,
            aircraft: default_aircraft(),
            real: [0.0; N_VARIABLES],
            integer: [0; N_VARIABLES],
            boolean: [false; N_VARIABLES],
            input_derivatives: [0.0; N_VARIABLES],
        };
        for v in &VARIABLES {
            let i = v.value_reference as usize;
            match v.start {
                Start::Real(x) => d.real[i] = x,
                Start::Boolean(b) => d.boolean[i] = b,
                Start::String(_) | Start::None => {}
            }
        }
        d.real[VR_MASS as usize] = d.real[VR_INITIAL_MASS as usize];
        d
    }

    fn options(&self) -> psmodel::ModelOptions {
        model::options(&self.real, &self.boolean)
    }

    /// Recomputes the outputs for the current values (mass: `initial_mass` before
    /// initialisation ends, the integrated mass afterwards).
    fn refresh_outputs(&mut self) -> Result<(), psmodel::ModelError> {
        if self.outputs_current {
            return Ok(());
        }
        let mass = match self.mode {
            Mode::Instantiated | Mode::InitializationMode => {
                self.real[VR_FUEL_BURNED as usize] = 0.0;
                self.real[VR_MASS as usize] = self.real[VR_INITIAL_MASS as usize];
                self.real[VR_INITIAL_MASS as usize]
            }
            _ => self.real[VR_MASS as usize],
        };
        let state = model::flight_state(&self.real, mass);
        let options = self.options();
        match evaluate(self.aircraft, &state, &options) {
            Ok(point) => {
                model::write_outputs(
                    self.aircraft,
                    &state,
                    &point,
                    self.boolean[VR_RELAXED_LIMITS as usize],
                    &mut self.real,
                    &mut self.integer,
                    &mut self.boolean,
                );
                self.outputs_current = true;
                Ok(())
            }
            Err(e) => {
                self.integer[VR_MODEL_STATUS as usize] = model::error_code(&e);
                Err(e)
            }
        }
    }
}

/// Log category indices (positions in `LOG_CATEGORIES`).
const CAT_WARNING: usize = 0;
const CAT_DISCARD: usize = 1;
const CAT_ERROR: usize = 2;
const CAT_FATAL: usize = 3;
const CAT_CALLS: usize = 4;
const ALL_CATEGORIES: u32 = (1 << LOG_CATEGORIES.len()) - 1;

const INSTANCE_MAGIC: u64 = 0x5053_4d5f_464d_5532; // "PSM_FMU2"
const STATE_MAGIC: u64 = 0x5053_4d5f_5354_4154; // "PSM_STAT"

/// A boxed FMU state as handed to the master (`fmi2FMUstate`).
#[derive(Debug, Clone)]
pub struct SavedState {
    magic: u64,
    pub data: ModelData,
}

impl SavedState {
    pub fn new(data: ModelData) -> SavedState {
        SavedState {
            magic: STATE_MAGIC,
            data,
        }
    }
    pub fn is_valid(&self) -> bool {
        self.magic == STATE_MAGIC
    }
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }
}

/// One FMU instance (`fmi2Component` is a `Box<Instance>`).
pub struct Instance {
    magic: u64,
    name: CString,
    logger: Option<fmi2CallbackLogger>,
    environment: fmi2ComponentEnvironment,
    log_mask: u32,
    log_mask_at_instantiation: u32,
    /// NUL-terminated copy of the aircraft code that fmi2GetString hands out.
    aircraft_type: CString,
    pub data: ModelData,
}

/// Text of a status for a message: "fmi2X: ..." is the convention.
fn category_of(status: Status) -> usize {
    match status {
        Status::Ok | Status::Pending => CAT_CALLS,
        Status::Warning => CAT_WARNING,
        Status::Discard => CAT_DISCARD,
        Status::Error => CAT_ERROR,
        Status::Fatal => CAT_FATAL,
    }
}

/// Replaces `%` by `%%` (the logger's message is a printf format) and NUL by a space.
pub fn escape_for_printf(message: &str) -> CString {
    let mut s = String::with_capacity(message.len() + 8);
    for c in message.chars() {
        match c {
            '%' => s.push_str("%%"),
            '\0' => s.push(' '),
            c => s.push(c),
        }
    }
    CString::new(s).unwrap_or_default()
}

/// Whether two communication points are the same (FMI masters compute times in
/// different ways, so exact equality is too strict): a few ulps of the time (8 ε
/// relative) plus 1 ps, so that the tolerance stays far below any real step even at
/// epoch-like start times (1.7e9 s: 3 µs).
pub fn is_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 8.0 * f64::EPSILON * a.abs().max(b.abs()) + 1e-12
}

impl Instance {
    /// A new instance at the start values. `name` must be non-empty (checked by the caller).
    pub fn new(
        name: &CStr,
        logger: Option<fmi2CallbackLogger>,
        environment: fmi2ComponentEnvironment,
        logging_on: bool,
    ) -> Instance {
        let mask = if logging_on { ALL_CATEGORIES } else { 0 };
        let data = ModelData::initial();
        let aircraft_type = CString::new(data.aircraft.icao()).unwrap_or_default();
        Instance {
            magic: INSTANCE_MAGIC,
            name: name.to_owned(),
            logger,
            environment,
            log_mask: mask,
            log_mask_at_instantiation: mask,
            aircraft_type,
            data,
        }
    }

    pub fn is_valid(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// Sends a message to the logger: always for non-OK statuses, for OK only when the
    /// `logCalls` category is on.
    pub fn log(&self, status: Status, message: &str) {
        let category = category_of(status);
        if status == Status::Ok && self.log_mask & (1 << category) == 0 {
            return;
        }
        log_to(
            self.logger,
            self.environment,
            &self.name,
            status,
            LOG_CATEGORIES[category].0,
            message,
        );
    }

    fn trace(&self, message: impl FnOnce() -> String) {
        if self.log_mask & (1 << CAT_CALLS) != 0 {
            self.log(Status::Ok, &message());
        }
    }

    /// Logs and returns `status`.
    fn fail(&self, status: Status, function: &str, message: &str) -> Status {
        self.log(status, &format!("{function}: {message}"));
        status
    }

    /// Error unless the current mode is in `mask`.
    fn check_mode(&self, function: &str, mask: u8) -> Result<(), Status> {
        if self.data.mode as u8 & mask != 0 {
            return Ok(());
        }
        let allowed: Vec<&str> = Mode::ALL
            .iter()
            .filter(|m| **m as u8 & mask != 0)
            .map(|m| m.name())
            .collect();
        Err(self.fail(
            Status::Error,
            function,
            &format!(
                "illegal call sequence: not allowed in state {} (allowed in: {})",
                self.data.mode.name(),
                allowed.join(", ")
            ),
        ))
    }

    /// Applies the FMI rule that an instance which returned fmi2Error (or Fatal) is in
    /// the error (fatal) state until Reset/SetFMUstate; returns `status`.
    pub fn finish(&mut self, status: Status) -> Status {
        match status {
            Status::Fatal => self.data.mode = Mode::Fatal,
            Status::Error if self.data.mode != Mode::Fatal => self.data.mode = Mode::Error,
            _ => {}
        }
        status
    }

    /// Called after a panic was caught: the instance is unusable.
    pub fn fatal(&mut self, function: &str, what: &str) {
        self.data.mode = Mode::Fatal;
        self.log(
            Status::Fatal,
            &format!("{function}: internal error ({what}); the instance is unusable"),
        );
    }

    // ---- debug logging ------------------------------------------------------------

    pub fn set_debug_logging(&mut self, on: bool, categories: &[Option<&CStr>]) -> Status {
        const F: &str = "fmi2SetDebugLogging";
        if let Err(s) = self.check_mode(F, allowed::DEBUG_LOGGING) {
            return s;
        }
        if categories.is_empty() {
            self.log_mask = if on { ALL_CATEGORIES } else { 0 };
            return Status::Ok;
        }
        // On with a list: exactly the listed categories (FMI 2.0 section 2.1.5); off with
        // a list: those are switched off, the others stay.
        let mut mask = if on { 0 } else { self.log_mask };
        for c in categories {
            let Some(c) = c else {
                return self.fail(Status::Error, F, "NULL category name");
            };
            let name = c.to_string_lossy();
            match LOG_CATEGORIES.iter().position(|(n, _)| *n == name) {
                Some(i) if on => mask |= 1 << i,
                Some(i) => mask &= !(1 << i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return self.fail(
                        Status::Error,
                        F,
                        &format!(
                            "unknown log category '{name}' (known: {})",
                            known.join(", ")
                        ),
                    );
                }
            }
        }
        self.log_mask = mask;
        Status::Ok
    }

    // ---- life cycle -----------------------------------------------------------------

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        const F: &str = "fmi2SetupExperiment";
        if let Err(s) = self.check_mode(F, allowed::SETUP_EXPERIMENT) {
            return s;
        }
        if !start_time.is_finite() {
            return self.fail(
                Status::Error,
                F,
                &format!("startTime = {start_time} must be finite"),
            );
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.fail(
                    Status::Error,
                    F,
                    &format!("stopTime = {stop} must be finite and >= startTime = {start_time}"),
                );
            }
        }
        self.trace(|| format!("{F}: startTime = {start_time}, stopTime = {stop_time:?}"));
        self.data.start_time = start_time;
        self.data.stop_time = stop_time;
        self.data.time = start_time;
        self.data.last_successful_time = start_time;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2EnterInitializationMode";
        if let Err(s) = self.check_mode(F, allowed::ENTER_INITIALIZATION) {
            return s;
        }
        self.trace(|| F.to_string());
        self.data.mode = Mode::InitializationMode;
        self.data.outputs_current = false;
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2ExitInitializationMode";
        if let Err(s) = self.check_mode(F, allowed::EXIT_INITIALIZATION) {
            return s;
        }
        self.trace(|| F.to_string());
        let d = &mut self.data;
        d.mode = Mode::StepComplete;
        d.real[VR_MASS as usize] = d.real[VR_INITIAL_MASS as usize];
        d.real[VR_FUEL_BURNED as usize] = 0.0;
        d.time = d.start_time;
        d.last_successful_time = d.start_time;
        d.terminated = false;
        d.outputs_current = false;
        if let Err(e) = self.data.refresh_outputs() {
            return self.fail(
                Status::Error,
                F,
                &format!("the initial point cannot be evaluated: {e}"),
            );
        }
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        const F: &str = "fmi2Terminate";
        if let Err(s) = self.check_mode(F, allowed::TERMINATE) {
            return s;
        }
        self.trace(|| F.to_string());
        self.data.mode = Mode::Terminated;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        const F: &str = "fmi2Reset";
        if let Err(s) = self.check_mode(F, allowed::RESET) {
            return s;
        }
        self.trace(|| F.to_string());
        self.data = ModelData::initial();
        self.log_mask = self.log_mask_at_instantiation;
        self.sync_aircraft_type();
        Status::Ok
    }

    fn sync_aircraft_type(&mut self) {
        self.aircraft_type = CString::new(self.data.aircraft.icao()).unwrap_or_default();
    }

    // ---- Get ------------------------------------------------------------------------

    /// Checks the value references of a Get or Set: known and of the right type.
    fn check_refs(&self, function: &str, vrs: &[u32], ty: VarType) -> Result<(), Status> {
        for &vr in vrs {
            match by_value_reference(vr) {
                None => {
                    return Err(self.fail(
                        Status::Error,
                        function,
                        &format!(
                            "unknown value reference {vr} (valid: 0 to {})",
                            N_VARIABLES - 1
                        ),
                    ))
                }
                Some(v) if v.var_type != ty => {
                    return Err(self.fail(
                        Status::Error,
                        function,
                        &format!(
                            "value reference {vr} is '{}', a {} variable, not {}",
                            v.name,
                            v.var_type.xml_name(),
                            ty.xml_name()
                        ),
                    ))
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    /// Brings the outputs up to date if any requested variable needs them. Only in the
    /// modes where values can change; elsewhere the last computed outputs are served.
    fn prepare_get(&mut self, function: &str, vrs: &[u32], ty: VarType) -> Result<(), Status> {
        self.check_mode(function, allowed::GET)?;
        self.check_refs(function, vrs, ty)?;
        let wants = |pred: &dyn Fn(&Variable) -> bool| {
            vrs.iter()
                .filter_map(|&vr| by_value_reference(vr))
                .any(|v| v.causality == Causality::Output && pred(v))
        };
        // Terminated too: inputs set just before fmi2Terminate must show in the outputs.
        if !matches!(
            self.data.mode,
            Mode::InitializationMode | Mode::StepComplete | Mode::Terminated
        ) || !wants(&|_| true)
        {
            return Ok(());
        }
        if let Err(e) = self.data.refresh_outputs() {
            // model_status stays readable (it says why the others are missing), and so
            // do the integrated mass and fuel burned, which need no evaluation.
            if wants(&|v| {
                !matches!(
                    v.value_reference,
                    VR_MODEL_STATUS | VR_MASS | VR_FUEL_BURNED
                )
            }) {
                return Err(self.fail(
                    Status::Discard,
                    function,
                    &format!("outputs unavailable, the point cannot be evaluated: {e}"),
                ));
            }
        }
        Ok(())
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        if let Err(s) = self.prepare_get("fmi2GetReal", vrs, VarType::Real) {
            return s;
        }
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            *out = self.data.real[*vr as usize];
        }
        Status::Ok
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        if let Err(s) = self.prepare_get("fmi2GetInteger", vrs, VarType::Integer) {
            return s;
        }
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            *out = self.data.integer[*vr as usize];
        }
        Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [fmi2Boolean]) -> Status {
        if let Err(s) = self.prepare_get("fmi2GetBoolean", vrs, VarType::Boolean) {
            return s;
        }
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            *out = if self.data.boolean[*vr as usize] {
                FMI2_TRUE
            } else {
                FMI2_FALSE
            };
        }
        Status::Ok
    }

    /// The only String variable is `aircraft_type`; the pointer stays valid until the
    /// next call that changes it.
    pub fn get_string(&mut self, vrs: &[u32], values: &mut [fmi2String]) -> Status {
        if let Err(s) = self.prepare_get("fmi2GetString", vrs, VarType::String) {
            return s;
        }
        for out in values.iter_mut() {
            *out = self.aircraft_type.as_ptr();
        }
        Status::Ok
    }

    // ---- Set ------------------------------------------------------------------------

    /// Checks mode, references, types and settability of every element before any
    /// value is written (a failing Set changes nothing).
    fn check_set(&self, function: &str, vrs: &[u32], ty: VarType) -> Result<(), Status> {
        self.check_mode(function, allowed::SET)?;
        self.check_refs(function, vrs, ty)?;
        for &vr in vrs {
            let v = &VARIABLES[vr as usize];
            let reason = match (v.causality, self.data.mode) {
                (Causality::Output, _) => Some("it is an output"),
                (Causality::Parameter, Mode::Instantiated | Mode::InitializationMode) => None,
                (Causality::Parameter, _) => {
                    Some("it is a fixed parameter, settable only before fmi2ExitInitializationMode")
                }
                (Causality::Input, _) => None,
            };
            if let Some(reason) = reason {
                return Err(self.fail(
                    Status::Error,
                    function,
                    &format!("cannot set '{}' (value reference {vr}): {reason}", v.name),
                ));
            }
        }
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        const F: &str = "fmi2SetReal";
        if let Err(s) = self.check_set(F, vrs, VarType::Real) {
            return s;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = &VARIABLES[vr as usize];
            if !in_range(v, x) {
                let range = match (v.min, v.max) {
                    _ if vr == VR_AIR_TEMPERATURE => {
                        format!("0 (ISA + isa_deviation) or {AIR_TEMPERATURE_MIN_K} to 350")
                    }
                    (Some(a), Some(b)) => format!("{a} to {b}"),
                    _ => "finite".to_string(),
                };
                let unit = v.unit.map(|u| format!(" {u}")).unwrap_or_default();
                let x = MessageValue(x);
                return self.fail(
                    Status::Error,
                    F,
                    &format!(
                        "{} = {x} is invalid (allowed: {range}{unit}); no value was set",
                        v.name
                    ),
                );
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.data.real[vr as usize] = x;
        }
        if !vrs.is_empty() {
            self.data.outputs_current = false;
        }
        Status::Ok
    }

    /// Stores first derivatives of Real inputs for the next fmi2DoStep (order 1 only:
    /// the inputs are extrapolated linearly over the step).
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        const F: &str = "fmi2SetRealInputDerivatives";
        if let Err(s) = self.check_mode(F, allowed::DERIVATIVES) {
            return s;
        }
        if let Err(s) = self.check_refs(F, vrs, VarType::Real) {
            return s;
        }
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = &VARIABLES[vr as usize];
            let problem = if v.causality != Causality::Input {
                Some(format!("'{}' is not an input", v.name))
            } else if order != 1 {
                Some(format!(
                    "order {order} for '{}': only first derivatives (order 1) are used",
                    v.name
                ))
            } else if !x.is_finite() {
                Some(format!("derivative of '{}' = {x} is not finite", v.name))
            } else {
                None
            };
            if let Some(problem) = problem {
                return self.fail(
                    Status::Error,
                    F,
                    &format!("value reference {vr}: {problem}; no derivative was set"),
                );
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.data.input_derivatives[vr as usize] = x;
        }
        Status::Ok
    }

    pub fn set_integer(&mut self, vrs: &[u32], _values: &[i32]) -> Status {
        // No Integer variable is settable (both are outputs): check_set reports it.
        if let Err(s) = self.check_set("fmi2SetInteger", vrs, VarType::Integer) {
            return s;
        }
        Status::Ok
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> Status {
        if let Err(s) = self.check_set("fmi2SetBoolean", vrs, VarType::Boolean) {
            return s;
        }
        for (&vr, &b) in vrs.iter().zip(values) {
            self.data.boolean[vr as usize] = b != FMI2_FALSE;
        }
        if !vrs.is_empty() {
            self.data.outputs_current = false;
        }
        Status::Ok
    }

    /// `values[i]` is `None` for a NULL string pointer.
    pub fn set_string(&mut self, vrs: &[u32], values: &[Option<&CStr>]) -> Status {
        const F: &str = "fmi2SetString";
        if let Err(s) = self.check_set(F, vrs, VarType::String) {
            return s;
        }
        let mut chosen = None;
        for value in values {
            let Some(value) = value else {
                return self.fail(Status::Error, F, "aircraft_type: NULL string");
            };
            let Ok(code) = value.to_str() else {
                return self.fail(Status::Error, F, "aircraft_type: not valid UTF-8");
            };
            match AircraftDatabase::embedded().get(code) {
                Ok(a) => chosen = Some(a),
                Err(e) => {
                    return self.fail(
                        Status::Error,
                        F,
                        &format!("aircraft_type: {e}; no value was set"),
                    )
                }
            }
        }
        if let Some(a) = chosen {
            self.data.aircraft = a;
            self.data.outputs_current = false;
            self.sync_aircraft_type();
        }
        Status::Ok
    }

    // ---- DoStep ---------------------------------------------------------------------

    /// Integrates the mass from `t` to `t + h` with the inputs varying linearly from
    /// their current values at the rates of fmi2SetRealInputDerivatives (held when none
    /// were set) and sets the outputs at `t + h` for the inputs extrapolated to `t + h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        const F: &str = "fmi2DoStep";
        if let Err(s) = self.check_mode(F, allowed::DO_STEP) {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                Status::Error,
                F,
                &format!("communicationStepSize = {h} must be finite and > 0"),
            );
        }
        if !(t.is_finite() && is_close(t, self.data.time)) {
            return self.fail(
                Status::Error,
                F,
                &format!(
                    "currentCommunicationPoint = {t} but the last communication point is {}",
                    self.data.time
                ),
            );
        }
        let end = t + h;
        if let Some(stop) = self.data.stop_time {
            if end > stop && !is_close(end, stop) {
                return self.fail(
                    Status::Error,
                    F,
                    &format!("the step to {end} passes stopTime = {stop}"),
                );
            }
        }
        self.trace(|| format!("{F}: t = {t}, h = {h}"));
        let d = &mut self.data;
        let mass = d.real[VR_MASS as usize];
        let state = model::flight_state(&d.real, mass);
        // Inputs at t + h: extrapolated linearly with the input derivatives (0 unless
        // set for this step), as the trajectory module interpolates between points.
        let mut end_real = d.real;
        for (x, dx) in end_real.iter_mut().zip(d.input_derivatives) {
            *x += h * dx;
        }
        d.input_derivatives = [0.0; N_VARIABLES];
        let end_inputs = model::flight_state(&end_real, mass);
        let options = d.options();
        let n = model::substeps(h, d.real[VR_MAX_SUBSTEP as usize]);
        match integrate_mass(d.aircraft, &state, &end_inputs, h, mass, &options, n) {
            Ok(step) => {
                let end_state = psmodel::FlightState {
                    mass_kg: step.final_mass_kg,
                    ..end_inputs
                };
                model::write_outputs(
                    d.aircraft,
                    &end_state,
                    &step.end_point,
                    d.boolean[VR_RELAXED_LIMITS as usize],
                    &mut d.real,
                    &mut d.integer,
                    &mut d.boolean,
                );
                d.real[VR_FUEL_BURNED as usize] += step.fuel_burned_kg;
                d.outputs_current = true;
                d.time = end;
                d.last_successful_time = end;
                Status::Ok
            }
            Err(e) => {
                d.mode = Mode::StepFailed;
                d.terminated = true;
                d.last_successful_time = t;
                d.integer[VR_MODEL_STATUS as usize] = model::error_code(&e);
                self.fail(
                    Status::Discard,
                    F,
                    &format!(
                        "step from t = {t} s discarded, the model cannot be evaluated: {e}; \
                         the FMU requests termination (last successful time {t} s)"
                    ),
                )
            }
        }
    }

    pub fn cancel_step(&mut self) -> Status {
        const F: &str = "fmi2CancelStep";
        if let Err(s) = self.check_mode(F, allowed::CANCEL_STEP) {
            return s;
        }
        self.fail(
            Status::Error,
            F,
            "no step is pending (fmi2DoStep is synchronous)",
        )
    }

    // ---- status queries -------------------------------------------------------------

    pub fn get_status(&mut self, function: &str, kind: fmi2StatusKind) -> Status {
        if let Err(s) = self.check_mode(function, allowed::STATUS) {
            return s;
        }
        self.fail(
            Status::Discard,
            function,
            &format!("status kind {kind} is not provided by this FMU"),
        )
    }

    pub fn get_real_status(&mut self, kind: fmi2StatusKind, value: &mut f64) -> Status {
        const F: &str = "fmi2GetRealStatus";
        if let Err(s) = self.check_mode(F, allowed::STATUS) {
            return s;
        }
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return self.get_status(F, kind);
        }
        *value = self.data.last_successful_time;
        Status::Ok
    }

    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind, value: &mut fmi2Boolean) -> Status {
        const F: &str = "fmi2GetBooleanStatus";
        if let Err(s) = self.check_mode(F, allowed::STATUS) {
            return s;
        }
        if kind != FMI2_TERMINATED {
            return self.get_status(F, kind);
        }
        *value = if self.data.terminated {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        };
        Status::Ok
    }

    // ---- unsupported capabilities ---------------------------------------------------

    pub fn unsupported(&mut self, function: &str, mask: u8, what: &str) -> Status {
        if let Err(s) = self.check_mode(function, mask) {
            return s;
        }
        self.fail(Status::Error, function, what)
    }

    // ---- FMU state --------------------------------------------------------------------

    pub fn check_get_state(&self) -> Result<(), Status> {
        self.check_mode("fmi2GetFMUstate", allowed::GET_FMU_STATE)
    }

    pub fn check_state_call(&self, function: &str) -> Result<(), Status> {
        self.check_mode(function, allowed::FMU_STATE)
    }

    pub fn restore(&mut self, data: &ModelData) {
        self.data = data.clone();
        self.sync_aircraft_type();
    }

    pub fn log_error(&self, function: &str, message: &str) -> Status {
        self.fail(Status::Error, function, message)
    }
}

/// Sends one message to an FMI logger (also used before an instance exists).
pub(crate) fn log_to(
    logger: Option<fmi2CallbackLogger>,
    environment: fmi2ComponentEnvironment,
    instance_name: &CStr,
    status: Status,
    category: &str,
    message: &str,
) {
    let Some(logger) = logger else { return };
    let message = escape_for_printf(message);
    let category = CString::new(category).unwrap_or_default();
    // SAFETY: the logger was given by the master for this purpose; every string is a
    // valid NUL-terminated C string that outlives the call; no variadic arguments are
    // passed and the message contains no conversion specification (all `%` doubled).
    unsafe {
        logger(
            environment,
            instance_name.as_ptr(),
            status as c_int,
            category.as_ptr(),
            message.as_ptr(),
        )
    };
}

/// Whether fmi2SetReal accepts `x` for `v`: finite, within min/max, and an
/// `air_temperature` either 0 (not given) or one the core evaluates.
fn in_range(v: &Variable, x: f64) -> bool {
    let gap = v.value_reference == VR_AIR_TEMPERATURE && x > 0.0 && x < AIR_TEMPERATURE_MIN_K;
    x.is_finite() && !v.min.is_some_and(|m| x < m) && !v.max.is_some_and(|m| x > m) && !gap
}

// ---- serialisation ------------------------------------------------------------------

const SERIAL_MAGIC: &[u8; 8] = b"PSFMUST1";

/// The byte form of a state: magic, GUID, times, flags, aircraft code, all values
/// (little-endian). A state of another build (other GUID) is refused.
pub fn serialize(data: &ModelData) -> Vec<u8> {
    let guid = crate::model_description::guid().as_bytes();
    let icao = data.aircraft.icao().as_bytes();
    let mut b = Vec::with_capacity(serialized_size(data));
    b.extend_from_slice(SERIAL_MAGIC);
    b.push(guid.len() as u8);
    b.extend_from_slice(guid);
    b.push(data.mode as u8);
    b.extend_from_slice(&data.start_time.to_le_bytes());
    b.push(data.stop_time.is_some() as u8);
    b.extend_from_slice(&data.stop_time.unwrap_or(0.0).to_le_bytes());
    b.extend_from_slice(&data.time.to_le_bytes());
    b.extend_from_slice(&data.last_successful_time.to_le_bytes());
    b.push(data.terminated as u8);
    b.push(data.outputs_current as u8);
    b.push(icao.len() as u8);
    b.extend_from_slice(icao);
    for x in data.real {
        b.extend_from_slice(&x.to_le_bytes());
    }
    for x in data.integer {
        b.extend_from_slice(&x.to_le_bytes());
    }
    for x in data.boolean {
        b.push(x as u8);
    }
    for x in data.input_derivatives {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b
}

/// Size of `serialize(data)` in bytes.
pub fn serialized_size(data: &ModelData) -> usize {
    // magic, GUID length + GUID, mode, start time, stop flag + stop time, time, last
    // successful time, two flags, aircraft code length + code, the value arrays.
    8 + 1
        + crate::model_description::guid().len()
        + 1
        + 8
        + 1
        + 8
        + 8
        + 8
        + 2
        + 1
        + data.aircraft.icao().len()
        + N_VARIABLES * (8 + 4 + 1 + 8)
}

struct ByteReader<'a> {
    bytes: &'a [u8],
}

impl<'a> ByteReader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.bytes.len() < n {
            return Err("the byte vector is too short".into());
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn bool(&mut self) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            x => Err(format!("invalid boolean byte {x}")),
        }
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().map_err(|_| "short")?,
        ))
    }
    /// A time: must be finite (values are restored as written; inputs are checked
    /// again by the model when used).
    fn time(&mut self) -> Result<f64, String> {
        let x = self.f64()?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(format!("non-finite time {x}"))
        }
    }
    fn i32(&mut self) -> Result<i32, String> {
        Ok(i32::from_le_bytes(
            self.take(4)?.try_into().map_err(|_| "short")?,
        ))
    }
}

/// Parses `serialize`'s output; every field is checked.
pub fn deserialize(bytes: &[u8]) -> Result<ModelData, String> {
    let mut r = ByteReader { bytes };
    if r.take(8)? != SERIAL_MAGIC {
        return Err("not a serialized PollSchumann FMU state".into());
    }
    let n = r.u8()? as usize;
    let guid = r.take(n)?;
    if guid != crate::model_description::guid().as_bytes() {
        return Err("the state was serialized by another build of the FMU (GUID differs)".into());
    }
    let code = r.u8()?;
    let mode = Mode::from_code(code).ok_or_else(|| format!("invalid mode code {code}"))?;
    if mode == Mode::Fatal {
        return Err("the state is in the Fatal mode, from which nothing may continue".into());
    }
    let start_time = r.time()?;
    let has_stop = r.bool()?;
    let stop = r.time()?;
    let time = r.time()?;
    let last_successful_time = r.time()?;
    let terminated = r.bool()?;
    let outputs_current = r.bool()?;
    let n = r.u8()? as usize;
    let icao = std::str::from_utf8(r.take(n)?).map_err(|_| "aircraft code is not UTF-8")?;
    let aircraft = AircraftDatabase::embedded()
        .get(icao)
        .map_err(|e| e.to_string())?;
    let mut data = ModelData {
        mode,
        start_time,
        stop_time: has_stop.then_some(stop),
        time,
        last_successful_time,
        terminated,
        outputs_current,
        aircraft,
        real: [0.0; N_VARIABLES],
        integer: [0; N_VARIABLES],
        boolean: [false; N_VARIABLES],
        input_derivatives: [0.0; N_VARIABLES],
    };
    for x in data.real.iter_mut() {
        *x = r.f64()?;
    }
    for x in data.integer.iter_mut() {
        *x = r.i32()?;
    }
    for x in data.boolean.iter_mut() {
        *x = r.bool()?;
    }
    for x in data.input_derivatives.iter_mut() {
        *x = r.f64()?;
        if !x.is_finite() {
            return Err(format!("non-finite input derivative {x}"));
        }
    }
    if !r.bytes.is_empty() {
        return Err(format!("{} unexpected trailing bytes", r.bytes.len()));
    }
    // The values fmi2SetReal would have refused are refused here too.
    for v in VARIABLES.iter().filter(|v| {
        v.var_type == VarType::Real
            && matches!(v.causality, Causality::Input | Causality::Parameter)
    }) {
        let x = data.real[v.value_reference as usize];
        if !in_range(v, x) {
            let x = MessageValue(x);
            return Err(format!("{} = {x} is outside its allowed range", v.name));
        }
    }
    Ok(data)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn instance() -> Instance {
        Instance::new(c"test", None, std::ptr::null_mut(), false)
    }

    fn initialised() -> Instance {
        let mut i = instance();
        assert_eq!(i.setup_experiment(0.0, Some(7200.0)), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        i
    }

    fn real(i: &mut Instance, vr: u32) -> f64 {
        let mut x = [f64::NAN];
        assert_eq!(i.get_real(&[vr], &mut x), Status::Ok);
        x[0]
    }

    #[test]
    fn start_values_are_served_in_initialization_mode() {
        let mut i = instance();
        i.enter_initialization_mode();
        for v in &VARIABLES {
            let vr = v.value_reference;
            match v.start {
                Start::Real(x) => assert_eq!(real(&mut i, vr), x, "{}", v.name),
                Start::Boolean(b) => {
                    let mut out = [-1];
                    assert_eq!(i.get_boolean(&[vr], &mut out), Status::Ok);
                    assert_eq!(out[0], b as i32, "{}", v.name);
                }
                Start::String(s) => {
                    let mut out = [std::ptr::null()];
                    assert_eq!(i.get_string(&[vr], &mut out), Status::Ok);
                    assert_eq!(unsafe { CStr::from_ptr(out[0]) }.to_str().unwrap(), s);
                }
                Start::None => {}
            }
        }
        // Outputs are computed at the initial mass.
        assert_eq!(real(&mut i, VR_MASS), 65_000.0);
        assert_eq!(real(&mut i, VR_FUEL_BURNED), 0.0);
        assert!(real(&mut i, VR_FUEL_FLOW) > 0.5);
    }

    #[test]
    fn one_step_matches_integrate_mass_and_conserves_mass() {
        let mut i = initialised();
        assert_eq!(i.do_step(0.0, 600.0), Status::Ok);
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let mut s = psmodel::FlightState::steady(65_000.0, 0.78, 350.0);
        s.latitude_deg = Some(45.0);
        s.temperature = psmodel::AirTemperature::IsaDeviation(0.0);
        let o = psmodel::ModelOptions::default();
        let r = integrate_mass(a, &s, &s, 600.0, 65_000.0, &o, 10).unwrap();
        assert_eq!(real(&mut i, VR_MASS), r.final_mass_kg);
        assert_eq!(real(&mut i, VR_FUEL_FLOW), r.end_point.fuel_flow_kg_s);
        let burned = real(&mut i, VR_FUEL_BURNED);
        assert!((real(&mut i, VR_MASS) + burned - 65_000.0).abs() < 1e-9);
        // About 10 min of A320 cruise: 0.6–0.75 kg/s.
        assert!((360.0..450.0).contains(&burned), "{burned}");
    }

    #[test]
    fn input_derivatives_make_the_step_a_linear_input_integration() {
        // A 300 s climb FL300 → FL330 at 3.048 m/s with Mach 0.76 → 0.78: the step
        // must be integrate_mass between the two end states, the outputs those of the
        // end state; the derivatives then fall back to 0 (the next step holds).
        let mut i = initialised();
        let vrs = [VR_FLIGHT_LEVEL, VR_MACH, VR_RATE_OF_CLIMB];
        assert_eq!(i.set_real(&vrs, &[300.0, 0.76, 3.048]), Status::Ok);
        let rates = [30.0 / 300.0, 0.02 / 300.0, 0.0];
        assert_eq!(
            i.set_real_input_derivatives(&vrs, &[1, 1, 1], &rates),
            Status::Ok
        );
        assert_eq!(i.do_step(0.0, 300.0), Status::Ok);
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let state = |fl: f64, mach: f64| {
            let mut s = psmodel::FlightState::steady(65_000.0, mach, fl);
            s.latitude_deg = Some(45.0);
            s.rate_of_climb_m_s = 3.048;
            s.temperature = psmodel::AirTemperature::IsaDeviation(0.0);
            s
        };
        let (s0, s1) = (
            state(300.0, 0.76),
            state(300.0 + 300.0 * rates[0], 0.76 + 300.0 * rates[1]),
        );
        let o = psmodel::ModelOptions::default();
        let r = integrate_mass(a, &s0, &s1, 300.0, 65_000.0, &o, 5).unwrap();
        assert_eq!(real(&mut i, VR_MASS), r.final_mass_kg);
        assert_eq!(real(&mut i, VR_FUEL_FLOW), r.end_point.fuel_flow_kg_s);
        assert_eq!(
            real(&mut i, VR_TRUE_AIRSPEED),
            r.end_point.true_airspeed_m_s
        );
        // The input variables keep the values the master set.
        assert_eq!(real(&mut i, VR_FLIGHT_LEVEL), 300.0);
        assert_eq!(i.data.input_derivatives, [0.0; N_VARIABLES]);
        let m = real(&mut i, VR_MASS);
        assert_eq!(i.do_step(300.0, 60.0), Status::Ok);
        let held = psmodel::FlightState { mass_kg: m, ..s0 };
        let r = integrate_mass(a, &held, &held, 60.0, m, &o, 1).unwrap();
        assert_eq!(real(&mut i, VR_MASS), r.final_mass_kg);
    }

    #[test]
    fn input_derivatives_other_than_first_order_of_inputs_are_errors() {
        let mut i = initialised();
        assert_eq!(
            i.set_real_input_derivatives(&[VR_MACH], &[2], &[0.0]),
            Status::Error
        );
        let mut i = initialised();
        assert_eq!(
            i.set_real_input_derivatives(&[VR_INITIAL_MASS], &[1], &[0.0]),
            Status::Error
        );
        let mut i = initialised();
        assert_eq!(
            i.set_real_input_derivatives(&[VR_MACH], &[1], &[f64::NAN]),
            Status::Error
        );
        let mut i = initialised();
        assert_eq!(
            i.set_real_input_derivatives(&[VR_MACH, VR_THRUST], &[1, 1], &[1e-4, 0.0]),
            Status::Error
        );
        assert_eq!(i.data.input_derivatives, [0.0; N_VARIABLES]);
        let mut i = instance();
        assert_eq!(
            i.set_real_input_derivatives(&[VR_MACH], &[1], &[0.0]),
            Status::Error
        );
    }

    #[test]
    fn mass_and_fuel_burned_stay_readable_when_the_point_cannot_be_evaluated() {
        let mut i = initialised();
        assert_eq!(i.do_step(0.0, 60.0), Status::Ok);
        let (m, burned) = (real(&mut i, VR_MASS), real(&mut i, VR_FUEL_BURNED));
        // A 60° climb angle at M0.78 (~140 m/s vertical): no solution for the point.
        assert_eq!(i.set_real(&[VR_RATE_OF_CLIMB], &[140.0]), Status::Ok);
        let mut x = [0.0; 2];
        assert_eq!(i.get_real(&[VR_MASS, VR_FUEL_BURNED], &mut x), Status::Ok);
        assert_eq!(x, [m, burned]);
        assert_eq!(i.get_real(&[VR_MASS, VR_THRUST], &mut x), Status::Discard);
        // In initialisation mode the mass is initial_mass even when unevaluable.
        let mut i = instance();
        assert_eq!(i.setup_experiment(0.0, None), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(
            i.set_real(&[VR_INITIAL_MASS, VR_RATE_OF_CLIMB], &[60_000.0, 140.0]),
            Status::Ok
        );
        assert_eq!(i.get_real(&[VR_MASS, VR_FUEL_BURNED], &mut x), Status::Ok);
        assert_eq!(x, [60_000.0, 0.0]);
    }

    #[test]
    fn outputs_after_terminate_belong_to_the_last_inputs() {
        let mut i = initialised();
        assert_eq!(i.do_step(0.0, 60.0), Status::Ok);
        let cruise = real(&mut i, VR_TRUE_AIRSPEED);
        assert_eq!(i.set_real(&[VR_MACH], &[0.70]), Status::Ok);
        assert_eq!(i.terminate(), Status::Ok);
        let slower = real(&mut i, VR_TRUE_AIRSPEED);
        assert!(
            (slower / cruise - 0.70 / 0.78).abs() < 1e-12,
            "{slower} {cruise}"
        );
    }

    #[test]
    fn debug_logging_with_categories_enables_exactly_those() {
        let mut i = Instance::new(c"test", None, std::ptr::null_mut(), true);
        assert_eq!(i.log_mask, ALL_CATEGORIES);
        assert_eq!(
            i.set_debug_logging(true, &[Some(c"logStatusError")]),
            Status::Ok
        );
        assert_eq!(i.log_mask, 1 << CAT_ERROR);
        assert_eq!(i.set_debug_logging(true, &[Some(c"logCalls")]), Status::Ok);
        assert_eq!(i.log_mask, 1 << CAT_CALLS);
        assert_eq!(i.set_debug_logging(true, &[]), Status::Ok);
        assert_eq!(i.set_debug_logging(false, &[Some(c"logCalls")]), Status::Ok);
        assert_eq!(i.log_mask, ALL_CATEGORIES & !(1 << CAT_CALLS));
        // An unknown name changes nothing.
        assert_eq!(
            i.set_debug_logging(true, &[Some(c"logCalls"), Some(c"x")]),
            Status::Error
        );
        assert_eq!(i.log_mask, ALL_CATEGORIES & !(1 << CAT_CALLS));
    }

    #[test]
    fn air_temperature_is_zero_or_evaluable() {
        let mut i = initialised();
        for bad in [1.0, 149.9] {
            assert_eq!(i.set_real(&[VR_AIR_TEMPERATURE], &[bad]), Status::Error);
            i = initialised();
        }
        assert_eq!(i.set_real(&[VR_AIR_TEMPERATURE], &[150.0]), Status::Ok);
        assert_eq!(i.set_real(&[VR_AIR_TEMPERATURE], &[0.0]), Status::Ok);
        assert_eq!(i.data.real[VR_AIR_TEMPERATURE as usize], 0.0);
    }

    #[test]
    fn illegal_calls_are_errors_and_enter_the_error_state() {
        let mut i = instance();
        assert_eq!(i.do_step(0.0, 1.0), Status::Error);
        let mut i = instance();
        let s = i.exit_initialization_mode();
        assert_eq!(i.finish(s), Status::Error);
        assert_eq!(i.data.mode, Mode::Error);
        assert_eq!(i.enter_initialization_mode(), Status::Error);
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.data.mode, Mode::Instantiated);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
    }

    #[test]
    fn bad_arguments_are_rejected_without_effect() {
        let mut i = initialised();
        let before = i.data.clone();
        assert_eq!(i.set_real(&[VR_MACH], &[f64::NAN]), Status::Error);
        assert_eq!(
            i.set_real(&[VR_MACH, VR_FLIGHT_LEVEL], &[0.5, 900.0]),
            Status::Error
        );
        assert_eq!(i.set_real(&[VR_THRUST], &[1.0]), Status::Error);
        assert_eq!(i.set_real(&[VR_INITIAL_MASS], &[60_000.0]), Status::Error);
        assert_eq!(i.set_real(&[999], &[1.0]), Status::Error);
        assert_eq!(i.set_real(&[VR_FLIGHT_IDLE], &[1.0]), Status::Error);
        let mut x = [0.0];
        assert_eq!(i.get_real(&[VR_MODEL_STATUS], &mut x), Status::Error);
        assert_eq!(i.get_real(&[u32::MAX], &mut x), Status::Error);
        assert_eq!(i.data.real, before.real);
        assert_eq!(i.do_step(0.0, 0.0), Status::Error);
        assert_eq!(i.do_step(0.0, -1.0), Status::Error);
        assert_eq!(i.do_step(0.0, f64::NAN), Status::Error);
        assert_eq!(i.do_step(5.0, 1.0), Status::Error);
        assert_eq!(i.do_step(0.0, 7300.0), Status::Error);
        assert_eq!(i.data.time, 0.0);
    }

    #[test]
    fn unknown_aircraft_is_rejected() {
        let mut i = instance();
        assert_eq!(
            i.set_string(&[VR_AIRCRAFT_TYPE], &[Some(c"A3200")]),
            Status::Error
        );
        assert_eq!(i.data.aircraft.icao(), "A320");
        let mut i = instance();
        assert_eq!(i.set_string(&[VR_AIRCRAFT_TYPE], &[None]), Status::Error);
        let mut i = instance();
        assert_eq!(
            i.set_string(&[VR_AIRCRAFT_TYPE], &[Some(c"b738")]),
            Status::Ok
        );
        assert_eq!(i.data.aircraft.icao(), "B738");
    }

    #[test]
    fn invalid_combination_discards_the_step_and_requests_termination() {
        let mut i = initialised();
        assert_eq!(i.do_step(0.0, 10.0), Status::Ok);
        let mass = real(&mut i, VR_MASS);
        // Mach 0.3 at FL 350 is ~89 m/s; a 60 m/s climb is a 42° climb angle.
        assert_eq!(
            i.set_real(&[VR_MACH, VR_RATE_OF_CLIMB], &[0.3, 60.0]),
            Status::Ok
        );
        // Reading an output now: Discard, but model_status says why.
        let mut x = [0.0];
        assert_eq!(i.get_real(&[VR_THRUST], &mut x), Status::Discard);
        let mut code = [0];
        assert_eq!(i.get_integer(&[VR_MODEL_STATUS], &mut code), Status::Ok);
        assert_eq!(code[0], model::MODEL_STATUS_INVALID_INPUT);
        assert_eq!(i.do_step(10.0, 10.0), Status::Discard);
        assert_eq!(i.data.mode, Mode::StepFailed);
        let mut t = 0.0;
        let mut term = 0;
        assert_eq!(
            i.get_real_status(FMI2_LAST_SUCCESSFUL_TIME, &mut t),
            Status::Ok
        );
        assert_eq!(i.get_boolean_status(FMI2_TERMINATED, &mut term), Status::Ok);
        assert_eq!((t, term), (10.0, 1));
        assert_eq!(real(&mut i, VR_MASS), mass);
        assert_eq!(i.terminate(), Status::Ok);
    }

    #[test]
    fn serialization_round_trips_and_rejects_garbage() {
        let mut i = initialised();
        i.do_step(0.0, 100.0);
        let bytes = serialize(&i.data);
        assert_eq!(bytes.len(), serialized_size(&i.data));
        assert_eq!(deserialize(&bytes).unwrap(), i.data);
        assert!(deserialize(&bytes[..bytes.len() - 1]).is_err());
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(deserialize(&longer).is_err());
        let mut bad = bytes.clone();
        bad[0] = b'X';
        assert!(deserialize(&bad).is_err());
        assert!(deserialize(&[]).is_err());
        // Values SetReal would refuse, and the Fatal mode, are refused.
        let at =
            |vr: u32| serialized_size(&i.data) - N_VARIABLES * (8 + 4 + 1 + 8) + 8 * vr as usize;
        for (vr, x) in [(VR_MACH, f64::NAN), (VR_MACH, 1.5), (VR_INITIAL_MASS, -1.0)] {
            let mut bad = bytes.clone();
            bad[at(vr)..at(vr) + 8].copy_from_slice(&x.to_le_bytes());
            let e = deserialize(&bad).unwrap_err();
            assert!(e.contains(VARIABLES[vr as usize].name), "{e}");
        }
        let mut fatal = i.data.clone();
        fatal.mode = Mode::Fatal;
        assert!(deserialize(&serialize(&fatal))
            .unwrap_err()
            .contains("Fatal"));
    }

    #[test]
    fn printf_escaping() {
        assert_eq!(escape_for_printf("100% %s").to_str().unwrap(), "100%% %%s");
        assert_eq!(escape_for_printf("a\0b").to_str().unwrap(), "a b");
    }

    #[test]
    fn communication_points_tolerate_rounding_only() {
        assert!(is_close(0.2 + 0.10000000000000003, 0.3));
        assert!(is_close(1e6 + 4e-10, 1e6)); // 3 ulps
        assert!(!is_close(1e6 + 1e-7, 1e6));
        assert!(!is_close(1.0, 1.0 + 1e-6));
        assert!(is_close(0.0, 1e-13) && !is_close(0.0, 1e-11));
    }

    #[test]
    fn communication_points_at_epoch_start_times() {
        // startTime 1.7e9 s (a Unix time): a grid computed as start + n·h passes, a
        // point off by 1 s or 1 ms does not (the old 1e-9 relative tolerance let 1.7 s
        // through), nor does a step ending 1 ms past stopTime.
        let t0 = 1.7e9;
        let mut i = instance();
        assert_eq!(i.setup_experiment(t0, Some(t0 + 100.0)), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        for n in 0..10 {
            let t = t0 + n as f64 * 0.1;
            let next = t0 + (n + 1) as f64 * 0.1;
            assert_eq!(i.do_step(t, next - t), Status::Ok, "step {n}");
        }
        let mut late = instance();
        late.data = i.data.clone();
        assert_eq!(late.do_step(t0 + 1.0 + 1.0, 1.0), Status::Error);
        let mut late = instance();
        late.data = i.data.clone();
        assert_eq!(late.do_step(t0 + 1.0 + 1e-3, 1.0), Status::Error);
        let mut past = instance();
        past.data = i.data.clone();
        assert_eq!(past.do_step(t0 + 1.0, 99.001), Status::Error);
        assert_eq!(i.do_step(t0 + 1.0, 99.0), Status::Ok);
    }
}
