//! Flight-idle fuel flow (Section 7) and the ICAO LTO cycle below 3,000 ft (Section 8).

use super::aircraft::{handle, PsmAircraft};
use super::args::output;
use super::status::{guard, PsmStatus};
use psmodel::flight_idle::flight_idle_fuel_flow_kg_s;
use psmodel::lto::{
    lto_airborne_fuel_kg, mode_fuel_flow_kg_s, mode_fuel_kg, mode_thrust_n, LtoMode, APPROACH,
    CLIMB_OUT, TAKE_OFF,
};
use psmodel::ranges;

/// Total-aircraft flight-idle fuel flow at a flight level (−20 to 650), Eq. (65) with
/// Table 1, kg/s.
///
/// # Safety
/// Each pointer must be NULL or valid for its type (`aircraft` a live handle).
#[no_mangle]
pub unsafe extern "C" fn psm_flight_idle_compute(
    aircraft: *const PsmAircraft,
    flight_level: f64,
    fuel_flow_kg_s: *mut f64,
) -> PsmStatus {
    guard("psm_flight_idle_compute", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        let out = output(fuel_flow_kg_s, "fuel_flow_kg_s")?;
        ranges::FLIGHT_LEVEL.check(flight_level)?;
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(flight_idle_fuel_flow_kg_s(a, flight_level)) };
        Ok(())
    })
}

/// One mode of the ICAO LTO cycle for one aircraft (all engines).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PsmLtoMode {
    /// Thrust as a fraction of maximum take-off thrust.
    pub thrust_fraction: f64,
    /// Fuel flow as a fraction of the maximum take-off fuel flow.
    pub fuel_flow_fraction: f64,
    /// ICAO time in mode, s.
    pub time_s: f64,
    /// Total thrust in the mode (static, ISA sea level), N.
    pub thrust_n: f64,
    /// Total fuel flow in the mode, kg/s.
    pub fuel_flow_kg_s: f64,
    /// Fuel burnt over the ICAO time in mode, kg.
    pub fuel_kg: f64,
}

/// The airborne part of the ICAO LTO cycle (Section 8): take-off, climb-out, approach.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PsmLto {
    /// Take-off: 100 % thrust for 0.7 min.
    pub take_off: PsmLtoMode,
    /// Climb-out: 85 % thrust for 2.2 min (fuel flow 0.82 of take-off).
    pub climb_out: PsmLtoMode,
    /// Approach and landing: 30 % thrust for 4.0 min (fuel flow 0.28 of take-off).
    pub approach: PsmLtoMode,
    /// Fuel of the three modes together, kg.
    pub airborne_fuel_kg: f64,
}

fn mode(a: &psmodel::aircraft::Aircraft, m: &LtoMode) -> PsmLtoMode {
    PsmLtoMode {
        thrust_fraction: m.thrust_fraction,
        fuel_flow_fraction: m.fuel_flow_fraction,
        time_s: m.time_s,
        thrust_n: mode_thrust_n(a, m),
        fuel_flow_kg_s: mode_fuel_flow_kg_s(a, m),
        fuel_kg: mode_fuel_kg(a, m),
    }
}

/// Fuel flows and fuel of the airborne ICAO LTO modes (Section 8, Table 1 values).
///
/// # Safety
/// Each pointer must be NULL or valid for its type (`aircraft` a live handle).
#[no_mangle]
pub unsafe extern "C" fn psm_lto_compute(
    aircraft: *const PsmAircraft,
    lto: *mut PsmLto,
) -> PsmStatus {
    guard("psm_lto_compute", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        let out = output(lto, "lto")?;
        let value = PsmLto {
            take_off: mode(a, &TAKE_OFF),
            climb_out: mode(a, &CLIMB_OUT),
            approach: mode(a, &APPROACH),
            airborne_fuel_kg: lto_airborne_fuel_kg(a),
        };
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(value) };
        Ok(())
    })
}
