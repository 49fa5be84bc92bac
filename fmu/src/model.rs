//! The model of one instance: the variable values (everything an FMU state holds) and
//! the adapter to the core — the flight state and options from the variables, the mass
//! integration of a step, the outputs written back. No equation lives here, and no FMI
//! call rule (those are in `instance`).

use crate::mode::Mode;
use crate::variables::*;
use psmodel::integration::integrate_prepared;
use psmodel::limits::check_state;
use psmodel::performance::PreparedPoint;
use psmodel::point::{check_point, CheckedPoint};
use psmodel::{
    evaluate, AirTemperature, Aircraft, AircraftDatabase, FlightState, ModelError, ModelOptions,
    PointResult,
};

/// Most RK4 sub-steps in one fmi2DoStep (a 100-day step at the default 60 s sub-step);
/// longer steps use longer sub-steps rather than looping without bound.
pub const MAX_SUBSTEPS: u32 = 100_000;

/// `model_status` when the point could not be evaluated because an input is invalid.
pub const MODEL_STATUS_INVALID_INPUT: i32 = -1;
/// `model_status` reserved for a failed iteration: never set (the model's iteration
/// cannot fail; a non-converged mass-loss iteration is a flag in `model_flags`).
pub const MODEL_STATUS_NO_SOLUTION: i32 = -2;
/// `model_status` for any other evaluation failure.
pub const MODEL_STATUS_OTHER_ERROR: i32 = -3;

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
    /// The outputs are f(inputs, mass, parameters) for the current values (written
    /// into `real`/`integer`/`boolean`, or pending: `outputs_pending`).
    pub outputs_current: bool,
    /// The outputs of the last fmi2DoStep (at `last_end`) are not evaluated yet: they
    /// are evaluated and written when something reads them
    /// ([`Self::write_end_of_step`]), so a step that nobody reads costs the
    /// integration alone. True only while `outputs_current`.
    pub outputs_pending: bool,
    /// The state the last step ended at, for the outputs and for the next step (not
    /// part of the FMU state's byte form: without it the next step checks its state
    /// again, with the same result).
    pub last_end: Option<LastEnd>,
    /// The aircraft used: `aircraft_type` when it is not empty, else the `aircraft` item.
    pub aircraft: &'static Aircraft,
    /// The value of the `aircraft_type` String parameter (`None`: empty).
    pub aircraft_by_code: Option<&'static Aircraft>,
    pub real: [f64; N_VARIABLES],
    /// Integer and Enumeration values.
    pub integer: [i32; N_VARIABLES],
    pub boolean: [bool; N_VARIABLES],
    /// First time derivatives of the Real inputs (fmi2SetRealInputDerivatives, order
    /// 1), valid for the next fmi2DoStep only.
    pub input_derivatives: [f64; N_VARIABLES],
}

/// The end of the last step: its checked state at the final mass, the same prepared
/// for evaluation (`PreparedPoint`), and the fuel flow there once the outputs were
/// evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LastEnd {
    pub point: CheckedPoint,
    pub prepared: PreparedPoint,
    pub fuel_flow_kg_s: Option<f64>,
}

/// The aircraft of an `aircraft` item value (valid values only: checked on Set).
fn aircraft_of_item(value: i32) -> &'static Aircraft {
    let db = AircraftDatabase::embedded();
    db.by_index(value as usize - 1)
        .or_else(|| db.by_index(0))
        .expect("the embedded database is not empty")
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
            outputs_pending: false,
            last_end: None,
            aircraft: aircraft_of_item(1),
            aircraft_by_code: None,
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
                Start::Item(_) => d.integer[i] = start_item_value(v).unwrap_or(1),
                // The start is "" (the Enumeration decides): no look-up then.
                Start::String(code) if !code.is_empty() => {
                    d.aircraft_by_code = AircraftDatabase::embedded().get(code).ok()
                }
                Start::String(_) => {}
                Start::None => {}
            }
        }
        d.real[VR_MASS as usize] = d.real[VR_INITIAL_MASS as usize];
        d.select_aircraft();
        d
    }

    /// Applies the precedence: a non-empty `aircraft_type` wins over `aircraft`.
    pub fn select_aircraft(&mut self) {
        self.aircraft = self
            .aircraft_by_code
            .unwrap_or_else(|| aircraft_of_item(self.integer[VR_AIRCRAFT as usize]));
        self.invalidate_outputs();
    }

    /// A value the outputs depend on changed: they are recomputed when next read.
    #[inline]
    pub fn invalidate_outputs(&mut self) {
        self.outputs_current = false;
        self.outputs_pending = false;
    }

    /// Writes the outputs of the last step into the output variables if they are not
    /// there yet (every reader of an output calls this first).
    #[inline]
    pub fn write_end_of_step(&mut self) {
        if !self.outputs_pending {
            return;
        }
        self.outputs_pending = false;
        let options = self.options();
        if let Some(end) = &mut self.last_end {
            // integrate_checked's end point, bit for bit.
            let point = end.prepared.evaluate(self.aircraft, &options);
            end.fuel_flow_kg_s = Some(point.fuel_flow_kg_s);
            let state = *end.point.state();
            self.write_outputs(&state, &point);
        }
    }

    pub fn options(&self) -> ModelOptions {
        ModelOptions {
            deterioration_factor: self.real[VR_DETERIORATION_FACTOR as usize],
            lower_calorific_value_j_kg: self.real[VR_LOWER_CALORIFIC_VALUE as usize],
            flight_idle_floor: self.boolean[VR_FLIGHT_IDLE_FLOOR as usize],
            constant_gravity: self.boolean[VR_CONSTANT_GRAVITY as usize],
        }
    }

    /// The core's flight state from the input values `real`, with mass `mass_kg`. The
    /// temperature is the input that `temperature_input` names; the latitude is always
    /// given (`constant_gravity`, an option, decides whether it is used).
    pub fn flight_state(&self, real: &[f64; N_VARIABLES], mass_kg: f64) -> FlightState {
        let temperature = match self.integer[VR_TEMPERATURE_INPUT as usize] {
            TEMPERATURE_FROM_AIR_TEMPERATURE => {
                AirTemperature::Kelvin(real[VR_AIR_TEMPERATURE as usize])
            }
            _ => AirTemperature::IsaDeviation(real[VR_ISA_DEVIATION as usize]),
        };
        FlightState {
            mass_kg,
            mach: real[VR_MACH as usize],
            flight_level: real[VR_FLIGHT_LEVEL as usize],
            temperature,
            rate_of_climb_m_s: real[VR_RATE_OF_CLIMB as usize],
            true_airspeed_rate_m_s2: real[VR_TRUE_AIRSPEED_RATE as usize],
            tailwind_m_s: real[VR_TAILWIND as usize],
            tailwind_rate_m_s2: real[VR_TAILWIND_RATE as usize],
            latitude_deg: Some(real[VR_LATITUDE as usize]),
            ground_track: None,
        }
    }

    /// Recomputes the outputs for the current values (mass: `initial_mass` before
    /// initialisation ends, the integrated mass afterwards).
    pub fn refresh_outputs(&mut self) -> Result<(), ModelError> {
        self.write_end_of_step();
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
        let state = self.flight_state(&self.real, mass);
        match evaluate(self.aircraft, &state, &self.options()) {
            Ok(point) => {
                self.write_outputs(&state, &point);
                self.outputs_current = true;
                Ok(())
            }
            Err(e) => {
                self.integer[VR_MODEL_STATUS as usize] = error_code(&e);
                Err(e)
            }
        }
    }

    /// Integrates the mass over `[t, t + h]` with the inputs varying linearly from
    /// their current values at the rates of fmi2SetRealInputDerivatives (held when none
    /// were set; the rates are used up) and sets the outputs at `t + h` for the inputs
    /// extrapolated to `t + h`, as the trajectory module interpolates between points
    /// (evaluated and written into the output variables when read: `outputs_pending`). On an error
    /// nothing but `model_status` changes.
    pub fn step(&mut self, h: f64) -> Result<(), ModelError> {
        let mass = self.real[VR_MASS as usize];
        let start = self.flight_state(&self.real, mass);
        // Only inputs have derivatives (fmi2SetRealInputDerivatives checks).
        let inputs = *INPUTS.start() as usize..=*INPUTS.end() as usize;
        let end = if self.input_derivatives[inputs].iter().all(|&dx| dx == 0.0) {
            start
        } else {
            let mut end_real = self.real;
            for (x, dx) in end_real.iter_mut().zip(self.input_derivatives) {
                *x += h * dx;
            }
            self.input_derivatives = [0.0; N_VARIABLES];
            self.flight_state(&end_real, mass)
        };
        let n = substeps(h, self.real[VR_MAX_SUBSTEP as usize]);
        match self.integrate(&start, &end, h, mass, n) {
            Ok(fuel_burned_kg) => {
                self.real[VR_FUEL_BURNED as usize] += fuel_burned_kg;
                self.outputs_current = true;
                Ok(())
            }
            Err(e) => {
                // The outputs stay those of the last step.
                self.write_end_of_step();
                self.integer[VR_MODEL_STATUS as usize] = error_code(&e);
                Err(e)
            }
        }
    }

    /// `integrate_mass` from `start` to `end` (at mass `mass_kg`) without the end
    /// point (`integrate_prepared`); sets the mass and the end of the step (`last_end`,
    /// its outputs pending) and returns the fuel burned. When the inputs are those the
    /// last step ended with, that step's checked and prepared state and, if its outputs
    /// were evaluated, its end fuel flow (this step's first RK4 stage) are used instead
    /// of being computed again: the same numbers, since neither the check nor the
    /// preparation depends on the mass and the parameters are fixed after
    /// initialisation.
    #[inline]
    fn integrate(
        &mut self,
        start: &FlightState,
        end: &FlightState,
        h: f64,
        mass_kg: f64,
        substeps: u32,
    ) -> Result<f64, ModelError> {
        let options = self.options();
        options.validate()?;
        let (prepared_start, checked_end);
        let (first, first_flow) = match &self.last_end {
            Some(last) if same_inputs(last.point.state(), start) => (
                &last.prepared,
                last.fuel_flow_kg_s
                    .filter(|_| last.point.state().mass_kg == mass_kg),
            ),
            _ => {
                let checked = check_point(self.aircraft, start, &options)?;
                prepared_start = PreparedPoint::new(self.aircraft, &checked, &options);
                (&prepared_start, None)
            }
        };
        let last = if end == start {
            first.point()
        } else {
            checked_end = check_point(self.aircraft, end, &options)?;
            &checked_end
        };
        let prepared = integrate_prepared(
            self.aircraft,
            first,
            last,
            h,
            mass_kg,
            first_flow,
            &options,
            substeps,
        )?;
        let point = *prepared.point();
        let final_mass_kg = point.state().mass_kg;
        self.real[VR_MASS as usize] = final_mass_kg;
        self.outputs_pending = true;
        self.last_end = Some(LastEnd {
            point,
            prepared,
            fuel_flow_kg_s: None,
        });
        Ok(mass_kg - final_mass_kg)
    }

    /// Writes a point's results into the output variables.
    fn write_outputs(&mut self, state: &FlightState, point: &PointResult) {
        let real = &mut self.real;
        real[VR_THRUST as usize] = point.thrust_n;
        real[VR_OVERALL_EFFICIENCY_IN_SERVICE as usize] = point.overall_efficiency_in_service;
        real[VR_FUEL_FLOW as usize] = point.fuel_flow_kg_s;
        real[VR_MASS as usize] = state.mass_kg;
        real[VR_LIFT_TO_DRAG as usize] = point.lift_to_drag;
        real[VR_LIFT_COEFFICIENT as usize] = point.lift_coefficient;
        real[VR_DRAG_COEFFICIENT as usize] = point.drag_coefficient;
        real[VR_THRUST_COEFFICIENT as usize] = point.thrust_coefficient;
        real[VR_TRUE_AIRSPEED as usize] = point.true_airspeed_m_s;
        real[VR_STATIC_AIR_TEMPERATURE as usize] = point.air_temperature_k;
        self.boolean[VR_FLIGHT_IDLE as usize] = point.flight_idle;
        let relaxed = self.boolean[VR_RELAXED_LIMITS as usize];
        let limits = check_state(self.aircraft, state, point, relaxed);
        self.integer[VR_ENVELOPE_STATUS as usize] = limits.bits() as i32;
        self.integer[VR_MODEL_STATUS as usize] = point.flags.bits() as i32;
    }
}

/// Whether two flight states have the same inputs to the bit, mass aside (`==` would
/// take -0.0 for 0.0, and a reused state must be the one a new check would give).
fn same_inputs(a: &FlightState, b: &FlightState) -> bool {
    let bits = |s: &FlightState| {
        let (kind, t) = match s.temperature {
            AirTemperature::Isa => (0, 0),
            AirTemperature::IsaDeviation(x) => (1, x.to_bits()),
            AirTemperature::Kelvin(x) => (2, x.to_bits()),
        };
        (
            [
                s.mach,
                s.flight_level,
                s.rate_of_climb_m_s,
                s.true_airspeed_rate_m_s2,
                s.tailwind_m_s,
                s.tailwind_rate_m_s2,
            ]
            .map(f64::to_bits),
            (kind, t),
            s.latitude_deg.map(f64::to_bits),
        )
    };
    a.ground_track.is_none() && b.ground_track.is_none() && bits(a) == bits(b)
}

/// Number of RK4 sub-steps for a communication step of `step_s` (each ≤ `max_substep_s`).
pub fn substeps(step_s: f64, max_substep_s: f64) -> u32 {
    let n = (step_s / max_substep_s).ceil();
    if n >= MAX_SUBSTEPS as f64 {
        MAX_SUBSTEPS
    } else if n >= 1.0 {
        n as u32
    } else {
        1
    }
}

/// The `model_status` code of an evaluation error.
pub fn error_code(error: &ModelError) -> i32 {
    match error {
        ModelError::InvalidInput { .. } | ModelError::MassOutOfRange { .. } => {
            MODEL_STATUS_INVALID_INPUT
        }
        _ => MODEL_STATUS_OTHER_ERROR,
    }
}

/// Every bit `envelope_status` can have.
pub fn envelope_status_bits() -> i32 {
    psmodel::LimitFlags::ALL
        .iter()
        .fold(0u32, |a, (f, _)| a | f.bits()) as i32
}

/// Every bit a non-negative `model_status` can have.
pub fn model_status_bits() -> i32 {
    psmodel::ModelFlags::ALL
        .iter()
        .fold(0u32, |a, (f, _)| a | f.bits()) as i32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substeps_cover_the_step() {
        assert_eq!(substeps(10.0, 60.0), 1);
        assert_eq!(substeps(60.0, 60.0), 1);
        assert_eq!(substeps(60.000001, 60.0), 2);
        assert_eq!(substeps(3600.0, 60.0), 60);
        assert_eq!(substeps(1e-12, 60.0), 1);
        assert_eq!(substeps(1e300, 1e-3), MAX_SUBSTEPS);
    }

    #[test]
    fn same_inputs_is_bitwise_and_ignores_the_mass() {
        let a = FlightState::steady(60_000.0, 0.78, 350.0);
        assert!(same_inputs(&a, &FlightState { mass_kg: 1.0, ..a }));
        assert!(!same_inputs(
            &a,
            &FlightState {
                mach: 0.7800000001,
                ..a
            }
        ));
        let zero = FlightState {
            tailwind_m_s: 0.0,
            ..a
        };
        let minus_zero = FlightState {
            tailwind_m_s: -0.0,
            ..a
        };
        assert!(zero == minus_zero && !same_inputs(&zero, &minus_zero));
        let t = |x| FlightState {
            temperature: x,
            ..a
        };
        assert!(!same_inputs(
            &t(AirTemperature::IsaDeviation(0.0)),
            &t(AirTemperature::Kelvin(0.0))
        ));
        assert!(!same_inputs(
            &FlightState {
                latitude_deg: Some(0.0),
                ..a
            },
            &FlightState {
                latitude_deg: None,
                ..a
            }
        ));
    }

    #[test]
    fn temperature_input_chooses_the_temperature() {
        let mut d = ModelData::initial();
        d.real[VR_ISA_DEVIATION as usize] = 10.0;
        d.real[VR_AIR_TEMPERATURE as usize] = 230.0;
        assert_eq!(
            d.flight_state(&d.real, 1.0).temperature,
            AirTemperature::IsaDeviation(10.0)
        );
        d.integer[VR_TEMPERATURE_INPUT as usize] = TEMPERATURE_FROM_AIR_TEMPERATURE;
        assert_eq!(
            d.flight_state(&d.real, 1.0).temperature,
            AirTemperature::Kelvin(230.0)
        );
    }

    #[test]
    fn a_non_empty_aircraft_type_wins_over_the_enumeration() {
        let db = AircraftDatabase::embedded();
        let mut d = ModelData::initial();
        assert_eq!(d.aircraft.icao(), "A320");
        d.integer[VR_AIRCRAFT as usize] = db.position("B77W").unwrap() as i32 + 1;
        d.select_aircraft();
        assert_eq!(d.aircraft.icao(), "B77W");
        d.aircraft_by_code = Some(db.get("E190").unwrap());
        d.select_aircraft();
        assert_eq!(d.aircraft.icao(), "E190");
        d.aircraft_by_code = None;
        d.select_aircraft();
        assert_eq!(d.aircraft.icao(), "B77W");
    }

    #[test]
    fn error_codes_are_negative_and_flags_fit_an_int() {
        let e = ModelError::InvalidInput {
            field: "mach",
            value: 0.0,
            allowed: "> 0",
        };
        assert_eq!(error_code(&e), -1);
        let io = ModelError::Io {
            path: "x".into(),
            message: "y".into(),
        };
        assert_eq!(error_code(&io), MODEL_STATUS_OTHER_ERROR);
        assert!(model_status_bits() > 0 && envelope_status_bits() > 0);
    }
}
