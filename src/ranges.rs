//! The allowed range of every input of the point model and its options: one table,
//! used by the core's checks (`point::validate_state`, `ModelOptions::validate`), the
//! C ABI's air-data, fuel and limits calls, the CLI, and open to the FMU's variable
//! table and the trajectory's sample checks.
//!
//! A range is closed (`min <= x <= max`) unless `min_exclusive` (`min < x <= max`);
//! NaN and infinities are never inside. `allowed` is the text an error message shows.

use crate::error::ModelError;

/// The accepted values of one input quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputRange {
    /// The input's name, as errors and the C/CLI/FMU faces spell it.
    pub field: &'static str,
    pub min: f64,
    pub max: f64,
    /// True when `min` itself is excluded (a mass of 0 is no aircraft).
    pub min_exclusive: bool,
    /// The range as an error message shows it.
    pub allowed: &'static str,
}

impl InputRange {
    const fn closed(field: &'static str, min: f64, max: f64, allowed: &'static str) -> Self {
        InputRange {
            field,
            min,
            max,
            min_exclusive: false,
            allowed,
        }
    }

    /// Whether `value` is accepted. Written with `&` rather than `&&` so that a loop
    /// over many values compiles to comparisons and masks, without branches.
    #[inline(always)]
    pub fn contains(&self, value: f64) -> bool {
        let above_min = if self.min_exclusive {
            value > self.min
        } else {
            value >= self.min
        };
        // Both bounds are finite, so NaN and ±inf fail one of the comparisons.
        above_min & (value <= self.max)
    }

    /// The closed bounds [a, b] of the values this range accepts that also lie in
    /// [`lo`, `hi`]: `a <= x && x <= b` exactly when `self.contains(x) && lo <= x &&
    /// x <= hi` (NaN in neither), two comparisons instead of four for a loop over many
    /// values.
    #[inline]
    pub fn within(&self, lo: f64, hi: f64) -> (f64, f64) {
        let min = if self.min_exclusive {
            self.min.next_up()
        } else {
            self.min
        };
        (min.max(lo), self.max.min(hi))
    }

    /// `value` when accepted, else the error naming the field, the value and the range.
    #[inline]
    pub fn check(&self, value: f64) -> Result<f64, ModelError> {
        if self.contains(value) {
            Ok(value)
        } else {
            Err(self.error(value))
        }
    }

    /// The error for a value outside the range.
    #[cold]
    pub fn error(&self, value: f64) -> ModelError {
        ModelError::InvalidInput {
            field: self.field,
            value,
            allowed: self.allowed,
        }
    }
}

/// Total aircraft mass, kg: any plausible aircraft (the type's own range, 0.2–1.5 MTOM,
/// is `Aircraft::mass_range_kg`).
pub const MASS_KG: InputRange = InputRange {
    field: "mass_kg",
    min: 0.0,
    max: 2.0e6,
    min_exclusive: true,
    allowed: "0 < mass_kg <= 2e6",
};
/// Flight Mach number. Below Mach 0.001 (0.34 m/s) the aircraft is standing still and
/// M² heads for underflow (C_L = inf, NaN fuel flow): an input error, not a flagged point.
pub const MACH: InputRange = InputRange::closed("mach", 1e-3, 0.99, "0.001 to 0.99");
/// Flight level (pressure altitude in hundreds of feet).
pub const FLIGHT_LEVEL: InputRange = InputRange::closed("flight_level", -20.0, 650.0, "-20 to 650");
/// Deviation from the ISA temperature, K.
pub const ISA_DEVIATION_K: InputRange =
    InputRange::closed("isa_deviation_k", -80.0, 80.0, "-80 to 80 K");
/// Static air temperature, K (given, or ISA plus a deviation).
pub const AIR_TEMPERATURE_K: InputRange =
    InputRange::closed("air_temperature_k", 150.0, 350.0, "150 to 350 K");
/// True rate of climb, m/s (±29,500 ft/min).
pub const RATE_OF_CLIMB_M_S: InputRange =
    InputRange::closed("rate_of_climb_m_s", -150.0, 150.0, "-150 to 150 m/s");
/// Rate of change of true airspeed, m/s².
pub const TRUE_AIRSPEED_RATE_M_S2: InputRange =
    InputRange::closed("true_airspeed_rate_m_s2", -30.0, 30.0, "-30 to 30 m/s2");
/// Tail-wind component along the heading, m/s.
pub const TAILWIND_M_S: InputRange =
    InputRange::closed("tailwind_m_s", -250.0, 250.0, "-250 to 250 m/s");
/// Rate of change of the tail-wind component, m/s².
pub const TAILWIND_RATE_M_S2: InputRange =
    InputRange::closed("tailwind_rate_m_s2", -30.0, 30.0, "-30 to 30 m/s2");
/// Geodetic latitude, degrees.
pub const LATITUDE_DEG: InputRange =
    InputRange::closed("latitude_deg", -90.0, 90.0, "-90 to 90 deg");
/// Ground speed for the Eötvös term of Eq. (7), m/s.
pub const GROUNDSPEED_M_S: InputRange =
    InputRange::closed("groundspeed_m_s", 0.0, 600.0, "0 to 600 m/s");
/// Ground track from true North, degrees.
pub const TRACK_DEG: InputRange = InputRange::closed("track_deg", -360.0, 720.0, "-360 to 720 deg");
/// In-service multiplier on η_o, Eq. (66).
pub const DETERIORATION_FACTOR: InputRange =
    InputRange::closed("deterioration_factor", 0.5, 1.0, "0.5 to 1");
/// Lower calorific value of the fuel, J/kg.
pub const LOWER_CALORIFIC_VALUE_J_KG: InputRange = InputRange::closed(
    "lower_calorific_value_j_kg",
    3.0e7,
    1.5e8,
    "3e7 to 1.5e8 J/kg",
);

// What a recorded trajectory row may hold, where it differs from the point model's
// ranges (a row on the ground has no Mach number the model accepts; the speeds are
// given in other forms). The trajectory's other checks use the ranges above.

/// Mach number of a trajectory row (0 on the ground).
pub const SAMPLE_MACH: InputRange = InputRange::closed("mach", 0.0, MACH.max, "0 to 0.99");
/// True airspeed of a trajectory row: M 0.99 at sea level, m/s.
pub const SAMPLE_TRUE_AIRSPEED_M_S: InputRange =
    InputRange::closed("true_airspeed_m_s", 0.0, 350.0, "0 to 350 m/s");
/// Calibrated airspeed of a trajectory row (≈ 583 kt), m/s.
pub const SAMPLE_CALIBRATED_AIRSPEED_M_S: InputRange =
    InputRange::closed("calibrated_airspeed_m_s", 0.0, 300.0, "0 to 300 m/s");
/// Ground speed of a trajectory row, m/s.
pub const SAMPLE_GROUNDSPEED_M_S: InputRange =
    InputRange::closed("groundspeed_m_s", 0.0, 400.0, "0 to 400 m/s");
/// Wind speed of a trajectory row (the strongest jet streams are below 110 m/s), m/s.
pub const SAMPLE_WIND_SPEED_M_S: InputRange =
    InputRange::closed("wind_speed_m_s", 0.0, 200.0, "0 to 200 m/s");
/// Pressure-altitude rate of a trajectory row: `RATE_OF_CLIMB_M_S`, ft/min.
pub const SAMPLE_VERTICAL_RATE_FT_MIN: InputRange = InputRange::closed(
    "vertical_rate_ft_min",
    -29_500.0,
    29_500.0,
    "-29500 to 29500 ft/min",
);

/// Every range above, in the order the checks apply them.
pub const ALL: [InputRange; 14] = [
    MASS_KG,
    MACH,
    FLIGHT_LEVEL,
    ISA_DEVIATION_K,
    AIR_TEMPERATURE_K,
    RATE_OF_CLIMB_M_S,
    TRUE_AIRSPEED_RATE_M_S2,
    TAILWIND_M_S,
    TAILWIND_RATE_M_S2,
    LATITUDE_DEG,
    GROUNDSPEED_M_S,
    TRACK_DEG,
    DETERIORATION_FACTOR,
    LOWER_CALORIFIC_VALUE_J_KG,
];

/// The range of an input by its field name.
pub fn by_field(field: &str) -> Option<&'static InputRange> {
    ALL.iter().find(|r| r.field == field)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_inside_and_their_neighbours_outside() {
        for r in ALL {
            let above = r.max + r.max.abs().max(1.0) * f64::EPSILON * 4.0;
            let below = r.min - r.min.abs().max(1.0) * f64::EPSILON * 4.0;
            assert!(r.contains(r.max), "{}", r.field);
            assert!(!r.contains(above), "{}", r.field);
            assert!(!r.contains(below), "{}", r.field);
            assert_eq!(r.contains(r.min), !r.min_exclusive, "{}", r.field);
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert!(!r.contains(bad), "{} {bad}", r.field);
            }
            assert_eq!(
                by_field(r.field),
                Some(&ALL[ALL.iter().position(|x| x == &r).unwrap()])
            );
        }
        assert!(MASS_KG.contains(f64::MIN_POSITIVE) && !MASS_KG.contains(0.0));
    }

    #[test]
    fn within_accepts_exactly_what_the_range_and_the_bounds_accept() {
        let values = [
            -1.0,
            -0.0,
            0.0,
            5e-324,
            1e-300,
            1.0,
            0.001,
            0.99,
            0.990_000_000_000_000_1,
            14_000.0,
            20_000.0,
            2.0e6,
            2.000_000_000_000_001e6,
            f64::NAN,
            f64::INFINITY,
        ];
        for r in ALL {
            for (lo, hi) in [
                (f64::MIN, f64::MAX),
                (0.0, 1.0),
                (14_000.0, 20_000.0),
                (-1.0, 0.0),
            ] {
                let (a, b) = r.within(lo, hi);
                for x in values {
                    assert_eq!(
                        (a <= x) & (x <= b),
                        r.contains(x) & (lo <= x) & (x <= hi),
                        "{} {x} in [{lo}, {hi}]",
                        r.field
                    );
                }
            }
        }
    }

    #[test]
    fn the_error_names_field_value_and_range() {
        assert_eq!(
            MACH.check(1.2).unwrap_err().to_string(),
            "mach = 1.2 is invalid (allowed: 0.001 to 0.99)"
        );
        assert_eq!(FLIGHT_LEVEL.check(350.0), Ok(350.0));
    }
}
