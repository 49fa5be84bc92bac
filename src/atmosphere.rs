//! The atmosphere: flight level ↔ static pressure, ISA temperature, and the state of the
//! air (speed of sound, density, viscosity) for any given temperature.
//!
//! The model works in a *general* atmosphere (the paper's central premise): pressure
//! follows from the flight level by definition (Eqs 50–51 / A13–A14), while the air
//! temperature is whatever the caller measured or forecast; ISA is only the default.

use crate::constants::*;
use crate::math;

/// Eq. (50): FL = 1454.4302 (1 − (p/p_SL)^0.190263) holds above this pressure ratio.
const TROPOPAUSE_SWITCH_RATIO: f64 = 0.223_363;
const FL_TROPO_COEFF: f64 = 1_454.430_2;
const FL_TROPO_EXPONENT: f64 = 0.190_263;
const FL_STRATO_COEFF: f64 = 49.020_22;
const FL_STRATO_LOG: f64 = 4.244_36;
/// The flight level where Eq. (50) gives the switch ratio, 1454.4302 (1 − 0.223363^0.190263)
/// = FL 360.89 (the double nearest the value computed in f64): `pressure_from_flight_level`
/// changes branch there. With the paper's rounded constants the two branches differ
/// there by 1.6e-7 relative.
const SWITCH_FLIGHT_LEVEL: f64 = 360.892_378_900_766_06;

/// Flight level from static pressure, Eqs (50) and (51) (= A13, A14 with more digits).
///
/// Valid up to the ISA stratosphere's upper end (20 km, FL 656).
#[inline]
pub fn flight_level_from_pressure(static_pressure_pa: f64) -> f64 {
    let ratio = static_pressure_pa / P_SL_ISA_PA;
    if ratio > TROPOPAUSE_SWITCH_RATIO {
        FL_TROPO_COEFF * (1.0 - ratio.powf(FL_TROPO_EXPONENT))
    } else {
        FL_STRATO_COEFF * (1.0 - FL_STRATO_LOG * ratio.ln())
    }
}

/// Static pressure from flight level: Eqs (50) and (51) solved for p.
#[inline(always)]
pub fn pressure_from_flight_level(flight_level: f64) -> f64 {
    // One ln and one exp whichever the branch (a select, so the batch loop vectorises):
    // the troposphere's power as exp(ln(·)/n), the stratosphere's exponential as is.
    // Their results stay normal doubles below ~FL 147,000 (`exp_normal`, `ln_normal`;
    // above, the pressure is held at ~3e-303 Pa rather than 0).
    let tropo = flight_level < SWITCH_FLIGHT_LEVEL;
    let tropo_log =
        math::ln_normal(1.0 - flight_level * (1.0 / FL_TROPO_COEFF)) * (1.0 / FL_TROPO_EXPONENT);
    let strato_log = (1.0 - flight_level * (1.0 / FL_STRATO_COEFF)) * (1.0 / FL_STRATO_LOG);
    math::exp_normal(if tropo { tropo_log } else { strato_log }) * P_SL_ISA_PA
}

/// Pressure altitude (ISA geopotential altitude H_ISA) in metres for a flight level.
#[inline]
pub fn pressure_altitude_m(flight_level: f64) -> f64 {
    flight_level * 100.0 * FOOT_M
}

/// ISA static temperature at a flight level (i.e. at H_ISA = 100·FL ft), K.
///
/// Troposphere: T_SL − 6.5 K/km; lower stratosphere (11–20 km): 216.65 K.
#[inline]
pub fn isa_temperature_k(flight_level: f64) -> f64 {
    let h = pressure_altitude_m(flight_level);
    if h < TROPOPAUSE_HEIGHT_M {
        T_SL_ISA_K - LAPSE_RATE_K_M * h
    } else {
        T_TP_ISA_K
    }
}

/// Speed of sound a = (γℜT)^½, m/s.
#[inline(always)]
pub fn speed_of_sound_m_s(air_temperature_k: f64) -> f64 {
    (GAMMA * GAS_CONSTANT_J_KG_K * air_temperature_k).sqrt()
}

/// Density of an ideal gas, ρ = p/(ℜT), kg/m³.
#[inline(always)]
pub fn density_kg_m3(static_pressure_pa: f64, air_temperature_k: f64) -> f64 {
    static_pressure_pa / (GAS_CONSTANT_J_KG_K * air_temperature_k)
}

/// Dynamic viscosity by Sutherland's law, μ = β_s T^{3/2}/(T + S), Pa·s.
///
/// The paper needs μ∞ for the Reynolds number (Eq. 34) but does not say how to get it;
/// Sutherland's law with the ICAO Doc 7488 constants (β_s = 1.458e-6, S = 110.4 K) is
/// the standard-atmosphere definition and is accurate to ~1 % over 150–400 K.
#[inline(always)]
pub fn dynamic_viscosity_pa_s(air_temperature_k: f64) -> f64 {
    SUTHERLAND_BETA * air_temperature_k * air_temperature_k.sqrt()
        / (air_temperature_k + SUTHERLAND_S_K)
}

/// Geopotential height H from geometric (geodetic) height h, Eq. (A8): H = r h/(r + h).
#[inline]
pub fn geopotential_from_geometric_m(geometric_height_m: f64, earth_radius_m: f64) -> f64 {
    earth_radius_m * geometric_height_m / (earth_radius_m + geometric_height_m)
}

/// Geometric height h from geopotential height H, Eq. (A8) inverted: h = r H/(r − H).
#[inline]
pub fn geometric_from_geopotential_m(geopotential_height_m: f64, earth_radius_m: f64) -> f64 {
    earth_radius_m * geopotential_height_m / (earth_radius_m - geopotential_height_m)
}

/// A general atmosphere as used for envelope work: ISA pressure–flight-level relation
/// with the temperature offset from ISA by a constant deviation (as in Figs 6–7).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Atmosphere {
    /// Temperature offset from ISA, K (0 = ISA).
    pub isa_deviation_k: f64,
}

impl Atmosphere {
    pub const ISA: Atmosphere = Atmosphere {
        isa_deviation_k: 0.0,
    };

    pub fn with_isa_deviation(isa_deviation_k: f64) -> Self {
        Atmosphere { isa_deviation_k }
    }

    /// Air temperature at a flight level, K.
    #[inline]
    pub fn temperature_k(&self, flight_level: f64) -> f64 {
        isa_temperature_k(flight_level) + self.isa_deviation_k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn isa_pressures_match_icao_table() {
        // ICAO Doc 7488 standard atmosphere at 0, 10000, 36000 and 45000 ft, from its
        // defining hydrostatic relations (tables: 1013.25, 696.82, 227.29, 147.48 hPa).
        let cases = [
            (0.0, 101_325.0),
            (100.0, 69_681.64),
            (360.0, 22_729.28),
            (450.0, 14_747.68),
        ];
        for (fl, p) in cases {
            let got = pressure_from_flight_level(fl);
            // The paper's 6-digit coefficients reproduce the table to better than 0.01 %.
            assert!(rel(got, p) < 1e-4, "FL{fl}: {got} vs {p}");
        }
    }

    #[test]
    fn flight_level_and_pressure_are_inverse() {
        let mut fl = -10.0;
        while fl <= 600.0 {
            let back = flight_level_from_pressure(pressure_from_flight_level(fl));
            assert!((back - fl).abs() < 1e-9, "{fl} -> {back}");
            fl += 7.3;
        }
    }

    #[test]
    fn branches_meet_at_the_tropopause() {
        // Eq. (50) and Eq. (51) evaluated at the switch ratio agree to 0.01 FL.
        let p = TROPOPAUSE_SWITCH_RATIO * P_SL_ISA_PA;
        let a = FL_TROPO_COEFF * (1.0 - TROPOPAUSE_SWITCH_RATIO.powf(FL_TROPO_EXPONENT));
        let b = FL_STRATO_COEFF * (1.0 - FL_STRATO_LOG * TROPOPAUSE_SWITCH_RATIO.ln());
        assert!((a - b).abs() < 0.01, "{a} {b}");
        assert_eq!(a, SWITCH_FLIGHT_LEVEL);
        // ISA tropopause: 11 km = FL 360.89.
        assert!((flight_level_from_pressure(p) - 360.89).abs() < 0.05);
    }

    #[test]
    fn air_properties_at_sea_level() {
        assert!((speed_of_sound_m_s(288.15) - 340.294).abs() < 1e-3);
        assert!((density_kg_m3(101_325.0, 288.15) - 1.225).abs() < 1e-4);
        // ICAO: μ_SL = 1.7894e-5 Pa s.
        assert!(rel(dynamic_viscosity_pa_s(288.15), 1.7894e-5) < 1e-4);
        assert_eq!(isa_temperature_k(400.0), 216.65);
        assert!((isa_temperature_k(100.0) - 268.338).abs() < 1e-3);
    }

    #[test]
    fn geopotential_round_trip() {
        let r = 6_371_000.0;
        let h = 12_000.0;
        let big_h = geopotential_from_geometric_m(h, r);
        // H is below h by ~h²/r = 22.6 m here (paper: < 0.25 %).
        assert!((h - big_h - 22.56).abs() < 0.1);
        assert!((geometric_from_geopotential_m(big_h, r) - h).abs() < 1e-6);
    }
}
