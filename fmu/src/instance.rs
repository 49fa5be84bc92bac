//! One FMU instance as the master sees it: the FMI 2.0 call layer. Each function checks
//! the state machine ([`crate::mode`]), its arguments and value references, reports
//! what is wrong through the logger ([`crate::logging`]), and leaves the values and the
//! computation to the model ([`crate::model`]); FMU states are in [`crate::snapshot`].
//! Safe Rust: `export` turns the C pointers into slices and calls these methods.

use crate::fmi2::*;
use crate::logging::Logger;
use crate::mode::{allowed, Mode};
use crate::model::{error_code, ModelData};
use crate::variables::*;
use psmodel::error::MessageValue as V;
use psmodel::AircraftDatabase;
use std::ffi::{CStr, CString};
use std::fmt;

const INSTANCE_MAGIC: u64 = 0x5053_4d5f_464d_5532; // "PSM_FMU2"

/// One FMU instance (`fmi2Component` is a `Box<Instance>`).
pub struct Instance {
    magic: u64,
    pub logger: Logger,
    /// NUL-terminated copy of `aircraft_type` that fmi2GetString hands out.
    aircraft_type: CString,
    pub data: ModelData,
}

/// Whether two communication points are the same (FMI masters compute times in
/// different ways, so exact equality is too strict): a few ulps of the time (8 ε
/// relative) plus 1 ps, so that the tolerance stays far below any real step even at
/// epoch-like start times (1.7e9 s: 3 µs).
pub fn is_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 8.0 * f64::EPSILON * a.abs().max(b.abs()) + 1e-12
}

/// "a" or "an" before a type name.
fn article(word: &str) -> &'static str {
    match word.as_bytes().first() {
        Some(b'A' | b'E' | b'I' | b'O' | b'U' | b'a' | b'e' | b'i' | b'o' | b'u') => "an",
        _ => "a",
    }
}

/// The allowed values of a variable, for messages: "1 to 67 (items of AircraftType)",
/// "0.001 to 0.99", "finite".
struct Allowed<'a>(&'a Variable);

impl fmt::Display for Allowed<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let unit = v.unit.map(|u| format!(" {u}")).unwrap_or_default();
        match (v.var_type, v.min, v.max) {
            (VarType::Enumeration(t), _, _) => {
                write!(f, "1 to {}, the items of {}", t.item_count(), t.name())
            }
            (_, Some(a), Some(b)) => write!(f, "{} to {}{unit}", V(a), V(b)),
            _ => write!(f, "finite"),
        }
    }
}

impl Instance {
    /// A new instance at the start values. `name` must be non-empty (checked by the
    /// caller). `loggingOn` of fmi2Instantiate does not matter (see [`Logger::new`]).
    pub fn new(
        name: &CStr,
        logger: Option<fmi2CallbackLogger>,
        environment: fmi2ComponentEnvironment,
    ) -> Instance {
        let mut i = Instance {
            magic: INSTANCE_MAGIC,
            logger: Logger::new(logger, environment, name),
            aircraft_type: CString::default(),
            data: ModelData::initial(),
        };
        i.sync_aircraft_type();
        i
    }

    /// An instance for an FMI 3.0 master (same model, same call layer).
    pub fn new_fmi3(
        name: &CStr,
        logger: Option<crate::fmi3::fmi3LogMessageCallback>,
        environment: fmi2ComponentEnvironment,
    ) -> Instance {
        let mut i = Instance::new(name, None, environment);
        i.logger = Logger::new_fmi3(logger, environment, name);
        i
    }

    pub fn is_valid(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// Traces a call when `logCalls` is on (formatted only then).
    #[inline(always)]
    fn trace(&self, message: fmt::Arguments) {
        self.logger.log(Status::Ok, message);
    }

    /// Logs "function: message" and returns `status` (the FMI 3.0 name of the function
    /// for an FMI 3.0 master).
    fn fail(&self, status: Status, function: &str, message: fmt::Arguments) -> Status {
        if self.logger.is_fmi3() {
            let function = crate::export3::fmi3_name(function);
            self.logger
                .log(status, format_args!("{function}: {message}"));
        } else {
            self.logger
                .log(status, format_args!("{function}: {message}"));
        }
        status
    }

    /// Error unless the current mode is in `mask`.
    #[inline]
    fn check_mode(&self, function: &str, mask: u8) -> Result<(), Status> {
        if self.data.mode.is_in(mask) {
            return Ok(());
        }
        Err(self.fail(
            Status::Error,
            function,
            format_args!(
                "illegal call sequence: not allowed in state {} (allowed in: {})",
                self.data.mode.name(),
                Mode::names_of(mask)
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
        self.fail(
            Status::Fatal,
            function,
            format_args!("internal error ({what}); the instance is unusable"),
        );
    }

    // ---- debug logging ------------------------------------------------------------

    pub fn set_debug_logging(&mut self, on: bool, categories: &[Option<&CStr>]) -> Status {
        const F: &str = "fmi2SetDebugLogging";
        if let Err(s) = self.check_mode(F, allowed::DEBUG_LOGGING) {
            return s;
        }
        match self.logger.set_categories(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail(Status::Error, F, format_args!("{e}")),
        }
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
                format_args!("startTime = {} must be finite", V(start_time)),
            );
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.fail(
                    Status::Error,
                    F,
                    format_args!(
                        "stopTime = {} must be finite and >= startTime = {}",
                        V(stop),
                        V(start_time)
                    ),
                );
            }
        }
        match stop_time {
            Some(stop) => self.trace(format_args!(
                "{F}: startTime = {} s, stopTime = {} s",
                V(start_time),
                V(stop)
            )),
            None => self.trace(format_args!(
                "{F}: startTime = {} s, no stopTime",
                V(start_time)
            )),
        }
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
        self.trace(format_args!("{F}"));
        self.data.mode = Mode::InitializationMode;
        self.data.invalidate_outputs();
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2ExitInitializationMode";
        if let Err(s) = self.check_mode(F, allowed::EXIT_INITIALIZATION) {
            return s;
        }
        self.trace(format_args!("{F}"));
        let d = &mut self.data;
        d.mode = Mode::StepComplete;
        d.real[VR_MASS as usize] = d.real[VR_INITIAL_MASS as usize];
        d.real[VR_FUEL_BURNED as usize] = 0.0;
        d.time = d.start_time;
        d.last_successful_time = d.start_time;
        d.terminated = false;
        d.invalidate_outputs();
        if let Err(e) = self.data.refresh_outputs() {
            return self.fail(
                Status::Error,
                F,
                format_args!(
                    "the initial point cannot be evaluated for the {}: {e}",
                    self.data.aircraft.icao()
                ),
            );
        }
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        const F: &str = "fmi2Terminate";
        if let Err(s) = self.check_mode(F, allowed::TERMINATE) {
            return s;
        }
        self.trace(format_args!("{F}"));
        self.data.mode = Mode::Terminated;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        const F: &str = "fmi2Reset";
        if let Err(s) = self.check_mode(F, allowed::RESET) {
            return s;
        }
        self.trace(format_args!("{F}"));
        self.data = ModelData::initial();
        self.logger.reset();
        self.sync_aircraft_type();
        Status::Ok
    }

    fn sync_aircraft_type(&mut self) {
        let code = self.data.aircraft_by_code.map_or(c"", |a| a.icao_c_str());
        if self.aircraft_type.as_c_str() != code {
            self.aircraft_type = code.to_owned();
        }
    }

    // ---- Get ------------------------------------------------------------------------

    /// Checks the value references of a Get or Set: known and of the right type
    /// (Enumerations are accessed as Integers).
    #[inline]
    fn check_refs(&self, function: &str, vrs: &[u32], ty: VarType) -> Result<(), Status> {
        for &vr in vrs {
            match by_value_reference(vr) {
                Some(v) if v.var_type.access_type() == ty => {}
                None => {
                    return Err(self.fail(
                        Status::Error,
                        function,
                        format_args!(
                            "unknown value reference {vr} (valid: 0 to {})",
                            N_VARIABLES - 1
                        ),
                    ))
                }
                Some(v) => {
                    let (is, wanted) = (v.var_type.xml_name(), ty.xml_name());
                    return Err(self.fail(
                        Status::Error,
                        function,
                        format_args!(
                            "value reference {vr} is '{}', {} {is} variable, not {} {wanted} one",
                            v.name,
                            article(is),
                            article(wanted)
                        ),
                    ));
                }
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
        if !wants(&|_| true) {
            return Ok(());
        }
        self.data.write_end_of_step();
        // Terminated too: inputs set just before fmi2Terminate must show in the outputs.
        if self.data.outputs_current
            || !matches!(
                self.data.mode,
                Mode::InitializationMode | Mode::StepComplete | Mode::Terminated
            )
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
                    format_args!("outputs unavailable, the point cannot be evaluated: {e}"),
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

    /// The only String variable is `aircraft_type` (its database spelling, or ""); the
    /// pointer stays valid until the next call that changes it.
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
    #[inline]
    fn check_set(&self, function: &str, vrs: &[u32], ty: VarType) -> Result<(), Status> {
        self.check_mode(function, allowed::SET)?;
        self.check_refs(function, vrs, ty)?;
        let initialising = matches!(
            self.data.mode,
            Mode::Instantiated | Mode::InitializationMode
        );
        for &vr in vrs {
            let v = &VARIABLES[vr as usize];
            let reason = match v.causality {
                Causality::Input => continue,
                Causality::Parameter if initialising => continue,
                Causality::Output => "it is an output",
                Causality::Parameter => {
                    "it is a fixed parameter, settable only before fmi2ExitInitializationMode"
                }
            };
            return Err(self.fail(
                Status::Error,
                function,
                format_args!("cannot set '{}' (value reference {vr}): {reason}", v.name),
            ));
        }
        Ok(())
    }

    /// Refuses a value outside its variable's declared range (= the accepted range).
    fn refuse(&self, function: &str, v: &Variable, value: f64) -> Status {
        self.fail(
            Status::Error,
            function,
            format_args!(
                "{} = {} is invalid (allowed: {}); no value was set",
                v.name,
                V(value),
                Allowed(v)
            ),
        )
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        const F: &str = "fmi2SetReal";
        if let Err(s) = self.check_mode(F, allowed::SET) {
            return s;
        }
        // One pass over the values with the range table of the phase (this is on
        // every step of a master); when anything is wrong the full checks below find
        // it and say what.
        let ranges = match self.data.mode {
            Mode::Instantiated | Mode::InitializationMode => &SET_REAL_RANGES_INITIALISING,
            _ => &SET_REAL_RANGES_RUNNING,
        };
        if !set_real_allowed(ranges, vrs, values) {
            if let Err(s) = self.check_set(F, vrs, VarType::Real) {
                return s;
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                let v = &VARIABLES[vr as usize];
                if !v.accepts(x) {
                    return self.refuse(F, v, x);
                }
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.data.real[vr as usize] = x;
        }
        if !vrs.is_empty() {
            self.data.invalidate_outputs();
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
                format!("'{}' is not an input", v.name)
            } else if order != 1 {
                format!(
                    "order {order} for '{}': only first derivatives (order 1) are used",
                    v.name
                )
            } else if !x.is_finite() {
                format!("derivative of '{}' = {} is not finite", v.name, V(x))
            } else {
                continue;
            };
            return self.fail(
                Status::Error,
                F,
                format_args!("value reference {vr}: {problem}; no derivative was set"),
            );
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.data.input_derivatives[vr as usize] = x;
        }
        Status::Ok
    }

    /// The Integer-valued parameters are the Enumerations `aircraft` and
    /// `temperature_input`; a value that is not an item is refused.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        const F: &str = "fmi2SetInteger";
        if let Err(s) = self.check_set(F, vrs, VarType::Integer) {
            return s;
        }
        for (&vr, &n) in vrs.iter().zip(values) {
            let v = &VARIABLES[vr as usize];
            if let VarType::Enumeration(t) = v.var_type {
                if !t.contains(n) {
                    return self.refuse(F, v, n as f64);
                }
            }
        }
        for (&vr, &n) in vrs.iter().zip(values) {
            self.data.integer[vr as usize] = n;
        }
        if !vrs.is_empty() {
            self.data.select_aircraft();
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
            self.data.invalidate_outputs();
        }
        Status::Ok
    }

    /// `values[i]` is `None` for a NULL string pointer. `aircraft_type`: an embedded
    /// code (case-insensitive), which then wins over `aircraft`, or "" for `aircraft`.
    pub fn set_string(&mut self, vrs: &[u32], values: &[Option<&CStr>]) -> Status {
        const F: &str = "fmi2SetString";
        if let Err(s) = self.check_set(F, vrs, VarType::String) {
            return s;
        }
        let mut chosen = None;
        for value in values {
            let Some(value) = value else {
                return self.fail(Status::Error, F, format_args!("aircraft_type: NULL string"));
            };
            let Ok(code) = value.to_str() else {
                return self.fail(
                    Status::Error,
                    F,
                    format_args!("aircraft_type: not valid UTF-8"),
                );
            };
            if code.trim().is_empty() {
                chosen = Some(None);
                continue;
            }
            match AircraftDatabase::embedded().get(code) {
                Ok(a) => chosen = Some(Some(a)),
                Err(e) => {
                    return self.fail(
                        Status::Error,
                        F,
                        format_args!(
                            "aircraft_type: {e}; no value was set (\"\" selects the aircraft parameter)"
                        ),
                    )
                }
            }
        }
        if let Some(a) = chosen {
            self.data.aircraft_by_code = a;
            self.data.select_aircraft();
            self.sync_aircraft_type();
        }
        Status::Ok
    }

    // ---- DoStep ---------------------------------------------------------------------

    /// Integrates the mass from `t` to `t + h` ([`ModelData::step`]) after checking the
    /// communication point and the step size.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        const F: &str = "fmi2DoStep";
        if let Err(s) = self.check_mode(F, allowed::DO_STEP) {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                Status::Error,
                F,
                format_args!("communicationStepSize = {} s must be finite and > 0", V(h)),
            );
        }
        if !(t.is_finite() && is_close(t, self.data.time)) {
            return self.fail(
                Status::Error,
                F,
                format_args!(
                    "currentCommunicationPoint = {} s but the last communication point is {} s",
                    V(t),
                    V(self.data.time)
                ),
            );
        }
        let end = t + h;
        if let Some(stop) = self.data.stop_time {
            if end > stop && !is_close(end, stop) {
                return self.fail(
                    Status::Error,
                    F,
                    format_args!("the step to {} s passes stopTime = {} s", V(end), V(stop)),
                );
            }
        }
        self.trace(format_args!("{F}: t = {} s, h = {} s", V(t), V(h)));
        match self.data.step(h) {
            Ok(()) => {
                self.data.time = end;
                self.data.last_successful_time = end;
                Status::Ok
            }
            Err(e) => {
                let d = &mut self.data;
                d.mode = Mode::StepFailed;
                d.terminated = true;
                d.last_successful_time = t;
                d.integer[VR_MODEL_STATUS as usize] = error_code(&e);
                self.fail(
                    Status::Discard,
                    F,
                    format_args!(
                        "step from t = {} s discarded, the model cannot be evaluated: {e}; \
                         the FMU requests termination (last successful time {} s)",
                        V(t),
                        V(t)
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
            format_args!("no step is pending (fmi2DoStep is synchronous)"),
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
            format_args!("status kind {kind} is not provided by this FMU"),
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
        self.fail(Status::Error, function, format_args!("{what}"))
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
        self.fail(Status::Error, function, format_args!("{message}"))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    use crate::model::MODEL_STATUS_INVALID_INPUT;
    use psmodel::integration::integrate_mass;

    pub(crate) fn instance() -> Instance {
        Instance::new(c"test", None, std::ptr::null_mut())
    }

    pub(crate) fn initialised() -> Instance {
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
                Start::Item(_) => {
                    let mut out = [-1];
                    assert_eq!(i.get_integer(&[vr], &mut out), Status::Ok);
                    assert_eq!(Some(out[0]), start_item_value(v), "{}", v.name);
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

    /// The outputs of a step are written when read: whether they are read after the
    /// step, after a snapshot, or only after a later step failed, they are the step's
    /// end point to the bit (and `model_status` the failure's code after it).
    #[test]
    fn the_outputs_of_an_unread_step_are_the_steps_end_point() {
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let mut s = psmodel::FlightState::steady(65_000.0, 0.78, 350.0);
        s.latitude_deg = Some(45.0);
        s.temperature = psmodel::AirTemperature::IsaDeviation(0.0);
        let o = psmodel::ModelOptions::default();
        let r = integrate_mass(a, &s, &s, 60.0, 65_000.0, &o, 1).unwrap();
        let outputs = |i: &mut Instance| {
            let mut x = [0.0; 3];
            let vrs = [VR_THRUST, VR_FUEL_FLOW, VR_MASS];
            assert_eq!(i.get_real(&vrs, &mut x), Status::Ok);
            let mut n = [0; 2];
            assert_eq!(
                i.get_integer(&[VR_MODEL_STATUS, VR_ENVELOPE_STATUS], &mut n),
                Status::Ok
            );
            (x, n)
        };
        let end = [
            r.end_point.thrust_n,
            r.end_point.fuel_flow_kg_s,
            r.final_mass_kg,
        ];
        let mut i = initialised();
        assert_eq!(i.do_step(0.0, 60.0), Status::Ok);
        assert!(i.data.outputs_pending);
        let saved = i.data.clone();
        let (x, status) = outputs(&mut i);
        assert_eq!(x, end);
        assert!(!i.data.outputs_pending);
        // A snapshot taken before the read gives the same outputs.
        let mut j = instance();
        j.data = saved.clone();
        assert_eq!(outputs(&mut j), (x, status));
        // The next step fails (its end has a 60° climb angle): the outputs stay those
        // of the last step, model_status says why.
        let mut k = instance();
        k.data = saved;
        assert_eq!(
            k.set_real_input_derivatives(&[VR_RATE_OF_CLIMB], &[1], &[2.0]),
            Status::Ok
        );
        assert_eq!(k.do_step(60.0, 70.0), Status::Discard);
        let (y, n) = outputs(&mut k);
        assert_eq!(y, end);
        assert_eq!(n, [MODEL_STATUS_INVALID_INPUT, status[1]]);
    }

    /// Steps with held inputs start from the last step's checked end and its fuel flow;
    /// a changed input is checked afresh. Every step is the core's to the bit.
    #[test]
    fn held_inputs_reuse_the_last_steps_end_with_the_same_numbers() {
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let mut s = psmodel::FlightState::steady(65_000.0, 0.78, 350.0);
        s.latitude_deg = Some(45.0);
        s.temperature = psmodel::AirTemperature::IsaDeviation(0.0);
        let o = psmodel::ModelOptions::default();
        let mut i = initialised();
        let mut m = 65_000.0;
        for k in 0..6 {
            if k == 3 || k == 4 {
                let mach = if k == 3 { 0.76 } else { 0.78 };
                assert_eq!(i.set_real(&[VR_MACH], &[mach]), Status::Ok);
                s.mach = mach;
            }
            let held = i
                .data
                .last_end
                .is_some_and(|l| l.point.state().mach == s.mach && l.point.state().mass_kg == m);
            assert_eq!(held, k > 0 && k != 3 && k != 4, "step {k}");
            assert_eq!(i.do_step(k as f64 * 60.0, 60.0), Status::Ok);
            let at = psmodel::FlightState { mass_kg: m, ..s };
            let r = integrate_mass(a, &at, &at, 60.0, m, &o, 1).unwrap();
            assert_eq!(real(&mut i, VR_MASS), r.final_mass_kg, "step {k}");
            assert_eq!(real(&mut i, VR_FUEL_FLOW), r.end_point.fuel_flow_kg_s);
            assert_eq!(real(&mut i, VR_THRUST), r.end_point.thrust_n);
            m = r.final_mass_kg;
        }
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
        assert_eq!(code[0], MODEL_STATUS_INVALID_INPUT);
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

    /// Every value inside a declared range is accepted by fmi2SetReal (no sentinel):
    /// the bounds and points across the range, for every Real input and parameter; a
    /// value just outside is refused with the range in the message.
    #[test]
    fn every_declared_range_is_the_accepted_range() {
        for v in VARIABLES
            .iter()
            .filter(|v| v.var_type == VarType::Real && v.causality != Causality::Output)
        {
            let (lo, hi) = (v.min.unwrap(), v.max.unwrap());
            for k in 0..=10 {
                let x = if k == 10 {
                    hi
                } else {
                    lo + (hi - lo) * k as f64 / 10.0
                };
                let mut i = instance();
                assert_eq!(
                    i.set_real(&[v.value_reference], &[x]),
                    Status::Ok,
                    "{} = {x}",
                    v.name
                );
                assert_eq!(i.data.real[v.value_reference as usize], x);
            }
            for x in [
                lo - 1e-9 * lo.abs().max(1e-3),
                hi + 1e-9 * hi.abs().max(1.0),
            ] {
                let mut i = instance();
                assert_eq!(
                    i.set_real(&[v.value_reference], &[x]),
                    Status::Error,
                    "{} = {x}",
                    v.name
                );
            }
        }
        // Enumerations: every item value, and nothing else.
        for (vr, n) in [(VR_AIRCRAFT, 67), (VR_TEMPERATURE_INPUT, 2)] {
            for k in 1..=n {
                assert_eq!(instance().set_integer(&[vr], &[k]), Status::Ok);
            }
            assert_eq!(instance().set_integer(&[vr], &[0]), Status::Error);
            assert_eq!(instance().set_integer(&[vr], &[n + 1]), Status::Error);
        }
        // The whole air_temperature range steps in the air_temperature mode (FL350,
        // M0.78: 150 K and 350 K are both evaluable).
        for t in [150.0, 216.65, 288.15, 350.0] {
            let mut i = instance();
            assert_eq!(
                i.set_integer(&[VR_TEMPERATURE_INPUT], &[TEMPERATURE_FROM_AIR_TEMPERATURE]),
                Status::Ok
            );
            assert_eq!(i.setup_experiment(0.0, None), Status::Ok);
            assert_eq!(i.enter_initialization_mode(), Status::Ok);
            assert_eq!(i.set_real(&[VR_AIR_TEMPERATURE], &[t]), Status::Ok);
            assert_eq!(i.exit_initialization_mode(), Status::Ok, "{t}");
            assert_eq!(i.do_step(0.0, 1.0), Status::Ok);
            assert_eq!(real(&mut i, VR_STATIC_AIR_TEMPERATURE), t);
        }
    }

    /// The Enumeration picks the aircraft when aircraft_type is empty (its start); a
    /// non-empty aircraft_type wins; setting it back to "" returns to the Enumeration.
    #[test]
    fn aircraft_enumeration_and_string_precedence() {
        let db = AircraftDatabase::embedded();
        let item = |code: &str| db.position(code).unwrap() as i32 + 1;
        let mut i = instance();
        assert_eq!(i.data.aircraft.icao(), "A320");
        assert_eq!(i.set_integer(&[VR_AIRCRAFT], &[item("B77W")]), Status::Ok);
        assert_eq!(i.data.aircraft.icao(), "B77W");
        assert_eq!(
            i.set_string(&[VR_AIRCRAFT_TYPE], &[Some(c"e190")]),
            Status::Ok
        );
        assert_eq!(i.data.aircraft.icao(), "E190");
        assert_eq!(i.set_integer(&[VR_AIRCRAFT], &[item("A388")]), Status::Ok);
        assert_eq!(i.data.aircraft.icao(), "E190");
        let mut s = [std::ptr::null()];
        i.enter_initialization_mode();
        assert_eq!(i.get_string(&[VR_AIRCRAFT_TYPE], &mut s), Status::Ok);
        assert_eq!(unsafe { CStr::from_ptr(s[0]) }, c"E190");
        assert_eq!(i.set_string(&[VR_AIRCRAFT_TYPE], &[Some(c"")]), Status::Ok);
        assert_eq!(i.data.aircraft.icao(), "A388");
        assert_eq!(i.get_string(&[VR_AIRCRAFT_TYPE], &mut s), Status::Ok);
        assert_eq!(unsafe { CStr::from_ptr(s[0]) }, c"");
        let mut n = [0];
        assert_eq!(i.get_integer(&[VR_AIRCRAFT], &mut n), Status::Ok);
        assert_eq!(n[0], item("A388"));
        // After initialisation both are fixed.
        assert_eq!(i.exit_initialization_mode(), Status::Error); // A388 at 65 t: too light
        let mut i = instance();
        i.set_integer(&[VR_AIRCRAFT], &[item("B738")]);
        assert_eq!(i.setup_experiment(0.0, None), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        assert_eq!(
            i.set_integer(&[VR_AIRCRAFT], &[item("A320")]),
            Status::Error
        );
    }
}
