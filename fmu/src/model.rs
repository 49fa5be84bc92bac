//! The adapter between the FMU's variables and the core model: builds the flight state
//! and the options from the variable values and writes a point's results back. No
//! equation lives here.

use crate::variables::*;
use psmodel::limits::check_state;
use psmodel::{AirTemperature, Aircraft, FlightState, ModelError, ModelOptions, PointResult};

/// Most RK4 sub-steps in one fmi2DoStep (a 100-day step at the default 60 s sub-step);
/// longer steps use longer sub-steps rather than looping without bound.
pub const MAX_SUBSTEPS: u32 = 100_000;

/// `model_status` when the point could not be evaluated because an input is invalid.
pub const MODEL_STATUS_INVALID_INPUT: i32 = -1;
/// `model_status` when an iterative solution failed.
pub const MODEL_STATUS_NO_SOLUTION: i32 = -2;
/// `model_status` for any other evaluation failure.
pub const MODEL_STATUS_OTHER_ERROR: i32 = -3;

/// The core's flight state from the input values, with mass `mass_kg`.
///
/// Temperature: `air_temperature` wins when > 0, else ISA + `isa_deviation`. The
/// latitude is always given; `constant_gravity` (an option) decides whether it is used.
pub fn flight_state(real: &[f64; N_VARIABLES], mass_kg: f64) -> FlightState {
    let air_temperature = real[VR_AIR_TEMPERATURE as usize];
    let temperature = if air_temperature > 0.0 {
        AirTemperature::Kelvin(air_temperature)
    } else {
        AirTemperature::IsaDeviation(real[VR_ISA_DEVIATION as usize])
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

/// The core's options from the parameter values.
pub fn options(real: &[f64; N_VARIABLES], boolean: &[bool; N_VARIABLES]) -> ModelOptions {
    ModelOptions {
        deterioration_factor: real[VR_DETERIORATION_FACTOR as usize],
        lower_calorific_value_j_kg: real[VR_LOWER_CALORIFIC_VALUE as usize],
        flight_idle_floor: boolean[VR_FLIGHT_IDLE_FLOOR as usize],
        constant_gravity: boolean[VR_CONSTANT_GRAVITY as usize],
    }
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
        ModelError::NoSolution { .. } => MODEL_STATUS_NO_SOLUTION,
        _ => MODEL_STATUS_OTHER_ERROR,
    }
}

/// Writes a point's results into the output variables.
#[allow(clippy::too_many_arguments)]
pub fn write_outputs(
    aircraft: &Aircraft,
    state: &FlightState,
    point: &PointResult,
    relaxed_limits: bool,
    real: &mut [f64; N_VARIABLES],
    integer: &mut [i32; N_VARIABLES],
    boolean: &mut [bool; N_VARIABLES],
) {
    real[VR_THRUST as usize] = point.thrust_n;
    real[VR_OVERALL_EFFICIENCY as usize] = point.overall_efficiency_in_service;
    real[VR_FUEL_FLOW as usize] = point.fuel_flow_kg_s;
    real[VR_MASS as usize] = state.mass_kg;
    real[VR_LIFT_TO_DRAG as usize] = point.lift_to_drag;
    real[VR_LIFT_COEFFICIENT as usize] = point.lift_coefficient;
    real[VR_DRAG_COEFFICIENT as usize] = point.drag_coefficient;
    real[VR_THRUST_COEFFICIENT as usize] = point.thrust_coefficient;
    real[VR_TRUE_AIRSPEED as usize] = point.true_airspeed_m_s;
    real[VR_STATIC_AIR_TEMPERATURE as usize] = point.air_temperature_k;
    boolean[VR_FLIGHT_IDLE as usize] = point.flight_idle;
    let limits = check_state(aircraft, state, point, relaxed_limits);
    integer[VR_ENVELOPE_STATUS as usize] = limits.bits() as i32;
    integer[VR_MODEL_STATUS as usize] = point.flags.bits() as i32;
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
    fn air_temperature_wins_over_isa_deviation_when_positive() {
        let mut real = [0.0; N_VARIABLES];
        real[VR_ISA_DEVIATION as usize] = 10.0;
        assert_eq!(
            flight_state(&real, 1.0).temperature,
            AirTemperature::IsaDeviation(10.0)
        );
        real[VR_AIR_TEMPERATURE as usize] = 230.0;
        assert_eq!(
            flight_state(&real, 1.0).temperature,
            AirTemperature::Kelvin(230.0)
        );
    }

    #[test]
    fn error_codes_are_negative_and_flags_fit_an_int() {
        let e = ModelError::InvalidInput {
            field: "mach",
            value: 0.0,
            allowed: "> 0",
        };
        assert_eq!(error_code(&e), -1);
        assert_eq!(error_code(&ModelError::NoSolution { what: "x" }), -2);
        let all = psmodel::ModelFlags::ALL
            .iter()
            .fold(0u32, |a, (f, _)| a | f.bits());
        assert!(all <= i32::MAX as u32);
        let all = psmodel::LimitFlags::ALL
            .iter()
            .fold(0u32, |a, (f, _)| a | f.bits());
        assert!(all <= i32::MAX as u32);
    }
}
