//! The names of 0.2 for the calls renamed to `psm_<object>_<verb>` in 0.3.0: thin
//! forwards, kept so that programs written for 0.2 compile (with a deprecation warning)
//! and old bindings that look symbols up by name (ctypes, dlsym) still find them. Each
//! behaves exactly as its new name; an error message names the new function. They go
//! in a later minor version (examples_c/README.md lists the renames).

use super::air_data::PsmAirProperties;
use super::aircraft::PsmAircraft;
use super::batch::{PsmBatchInput, PsmBatchOutput};
use super::fuel::PsmLto;
use super::limits::PsmEnvelope;
use super::point::{PsmFlightState, PsmOptions, PsmPointResult};
use super::status::PsmStatus;

/// Deprecated name of `psm_point_evaluate` (same arguments and behaviour).
///
/// # Safety
/// As `psm_point_evaluate`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_evaluate(
    aircraft: *const PsmAircraft,
    state: *const PsmFlightState,
    options: *const PsmOptions,
    result: *mut PsmPointResult,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe { super::point::psm_point_evaluate(aircraft, state, options, result) }
}

/// Deprecated name of `psm_point_evaluate_array` (same arguments and behaviour).
///
/// # Safety
/// As `psm_point_evaluate_array`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_evaluate_array(
    aircraft: *const PsmAircraft,
    options: *const PsmOptions,
    count: usize,
    states: *const PsmFlightState,
    results: *mut PsmPointResult,
    statuses: *mut u32,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe {
        super::batch::psm_point_evaluate_array(aircraft, options, count, states, results, statuses)
    }
}

/// Deprecated name of `psm_batch_evaluate` (same arguments and behaviour).
///
/// # Safety
/// As `psm_batch_evaluate`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_evaluate_batch(
    aircraft: *const PsmAircraft,
    options: *const PsmOptions,
    count: usize,
    input: *const PsmBatchInput,
    output: *const PsmBatchOutput,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe { super::batch::psm_batch_evaluate(aircraft, options, count, input, output) }
}

/// Deprecated name of `psm_batch_evaluate_parallel` (same arguments and behaviour).
///
/// # Safety
/// As `psm_batch_evaluate_parallel`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_evaluate_batch_parallel(
    aircraft: *const PsmAircraft,
    options: *const PsmOptions,
    count: usize,
    input: *const PsmBatchInput,
    output: *const PsmBatchOutput,
    threads: usize,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe {
        super::batch::psm_batch_evaluate_parallel(aircraft, options, count, input, output, threads)
    }
}

/// Deprecated name of `psm_limits_check` (same arguments and behaviour).
///
/// # Safety
/// As `psm_limits_check`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_check_limits(
    aircraft: *const PsmAircraft,
    state: *const PsmFlightState,
    options: *const PsmOptions,
    relaxed: u32,
    limit_flags: *mut u32,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe { super::limits::psm_limits_check(aircraft, state, options, relaxed, limit_flags) }
}

/// Deprecated name of `psm_envelope_compute` (same arguments and behaviour).
///
/// # Safety
/// As `psm_envelope_compute`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_envelope(
    aircraft: *const PsmAircraft,
    mass_kg: f64,
    isa_deviation_k: f64,
    relaxed: u32,
    mach: f64,
    envelope: *mut PsmEnvelope,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe {
        super::limits::psm_envelope_compute(
            aircraft,
            mass_kg,
            isa_deviation_k,
            relaxed,
            mach,
            envelope,
        )
    }
}

/// Deprecated name of `psm_climb_capability_compute` (same arguments and behaviour).
///
/// # Safety
/// As `psm_climb_capability_compute`.
#[no_mangle]
#[deprecated]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn psm_climb_capability(
    aircraft: *const PsmAircraft,
    mass_kg: f64,
    isa_deviation_k: f64,
    relaxed: u32,
    mach: f64,
    flight_level: f64,
    max_climb_thrust_n: *mut f64,
    residual_climb_rate_m_s: *mut f64,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe {
        super::limits::psm_climb_capability_compute(
            aircraft,
            mass_kg,
            isa_deviation_k,
            relaxed,
            mach,
            flight_level,
            max_climb_thrust_n,
            residual_climb_rate_m_s,
        )
    }
}

/// Deprecated name of `psm_flight_idle_compute` (same arguments and behaviour).
///
/// # Safety
/// As `psm_flight_idle_compute`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_flight_idle_fuel_flow(
    aircraft: *const PsmAircraft,
    flight_level: f64,
    fuel_flow_kg_s: *mut f64,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe { super::fuel::psm_flight_idle_compute(aircraft, flight_level, fuel_flow_kg_s) }
}

/// Deprecated name of `psm_lto_compute` (same arguments and behaviour).
///
/// # Safety
/// As `psm_lto_compute`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_lto(aircraft: *const PsmAircraft, lto: *mut PsmLto) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe { super::fuel::psm_lto_compute(aircraft, lto) }
}

/// Deprecated name of `psm_isa_temperature_from_flight_level` (same arguments and
/// behaviour).
///
/// # Safety
/// As `psm_isa_temperature_from_flight_level`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_isa_temperature(
    flight_level: f64,
    air_temperature_k: *mut f64,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe {
        super::air_data::psm_isa_temperature_from_flight_level(flight_level, air_temperature_k)
    }
}

/// Deprecated name of `psm_air_properties_compute` (same arguments and behaviour).
///
/// # Safety
/// As `psm_air_properties_compute`.
#[no_mangle]
#[deprecated]
pub unsafe extern "C" fn psm_air_properties(
    static_pressure_pa: f64,
    air_temperature_k: f64,
    properties: *mut PsmAirProperties,
) -> PsmStatus {
    // SAFETY: forwarded contract.
    unsafe {
        super::air_data::psm_air_properties_compute(
            static_pressure_pa,
            air_temperature_k,
            properties,
        )
    }
}
