//! Flight-idle fuel flow (Section 7, Eq. 65).

use crate::aircraft::Aircraft;

/// Flight-idle fuel flow relative to its sea-level static value, Eq. (65):
/// 1 − 0.178 (FL/100) + 0.0085 (FL/100)².
///
/// The fit covers the descent range (sea level to about FL 450); its minimum lies at
/// FL 1047, far above, so it stays positive and decreasing over the whole model range.
#[inline(always)]
pub fn flight_idle_ratio(flight_level: f64) -> f64 {
    let x = flight_level * 0.01;
    1.0 - 0.178 * x + 0.0085 * x * x
}

/// Total-aircraft flight-idle fuel flow at a flight level, kg/s (Eq. 65 with Table 1).
#[inline(always)]
pub fn flight_idle_fuel_flow_kg_s(aircraft: &Aircraft, flight_level: f64) -> f64 {
    aircraft.record.flight_idle_fuel_flow_kg_s * flight_idle_ratio(flight_level)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;

    #[test]
    fn eq65_values() {
        assert_eq!(flight_idle_ratio(0.0), 1.0);
        // FL 350: 1 − 0.623 + 0.104125.
        assert!((flight_idle_ratio(350.0) - 0.481125).abs() < 1e-12);
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        assert!((flight_idle_fuel_flow_kg_s(a, 350.0) - 0.22 * 0.481125).abs() < 1e-12);
    }
}
