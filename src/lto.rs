//! Take-off, climb-out and approach fuel from the ICAO LTO cycle (Section 8).
//!
//! Below 3,000 ft the flaps and undercarriage are likely deployed and the clean polar
//! does not apply; the paper instead uses the ICAO times in mode and the Table 1
//! maximum take-off fuel flow, scaled by 0.82 (85 % thrust) and 0.28 (30 % thrust).

use crate::aircraft::Aircraft;

/// One LTO mode: its name, the fraction of maximum take-off fuel flow and its time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LtoMode {
    pub name: &'static str,
    /// Thrust as a fraction of maximum take-off thrust.
    pub thrust_fraction: f64,
    /// Fuel flow as a fraction of maximum take-off fuel flow.
    pub fuel_flow_fraction: f64,
    /// ICAO time in mode, s.
    pub time_s: f64,
}

/// Take-off: maximum thrust for 0.7 min.
pub const TAKE_OFF: LtoMode = LtoMode {
    name: "take-off",
    thrust_fraction: 1.0,
    fuel_flow_fraction: 1.0,
    time_s: 0.7 * 60.0,
};
/// Climb-out: 85 % thrust for 2.2 min, fuel flow 0.82 of the take-off value.
pub const CLIMB_OUT: LtoMode = LtoMode {
    name: "climb-out",
    thrust_fraction: 0.85,
    fuel_flow_fraction: 0.82,
    time_s: 2.2 * 60.0,
};
/// Approach and landing: 30 % thrust for 4.0 min, fuel flow 0.28 of the take-off value.
pub const APPROACH: LtoMode = LtoMode {
    name: "approach",
    thrust_fraction: 0.30,
    fuel_flow_fraction: 0.28,
    time_s: 4.0 * 60.0,
};

/// The three airborne LTO modes of Section 8, in flight order.
pub const LTO_MODES: [LtoMode; 3] = [TAKE_OFF, CLIMB_OUT, APPROACH];

/// Total-aircraft fuel flow in a mode, kg/s.
#[inline]
pub fn mode_fuel_flow_kg_s(aircraft: &Aircraft, mode: &LtoMode) -> f64 {
    aircraft.record.max_takeoff_fuel_flow_kg_s * mode.fuel_flow_fraction
}

/// Total-aircraft thrust in a mode (static, ISA sea level), N.
#[inline]
pub fn mode_thrust_n(aircraft: &Aircraft, mode: &LtoMode) -> f64 {
    aircraft.record.max_takeoff_thrust_kn * 1e3 * mode.thrust_fraction
}

/// Fuel burnt in a mode over its ICAO time, kg.
#[inline]
pub fn mode_fuel_kg(aircraft: &Aircraft, mode: &LtoMode) -> f64 {
    mode_fuel_flow_kg_s(aircraft, mode) * mode.time_s
}

/// Fuel of take-off, climb-out and approach together, kg.
pub fn lto_airborne_fuel_kg(aircraft: &Aircraft) -> f64 {
    LTO_MODES.iter().map(|m| mode_fuel_kg(aircraft, m)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;

    #[test]
    fn a320_lto_fuel() {
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        // 2.15 kg/s × (42 s + 0.82·132 s + 0.28·240 s) = 2.15 × 217.44 s.
        assert!((lto_airborne_fuel_kg(a) - 2.15 * 217.44).abs() < 1e-9);
        assert!((mode_fuel_flow_kg_s(a, &CLIMB_OUT) - 1.763).abs() < 1e-12);
    }
}
