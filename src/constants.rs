//! Physical constants, each named once with its source.
//!
//! ISA values are from the Manual of the ICAO Standard Atmosphere (Doc 7488/3, 1993),
//! the paper's Ref. 9. Everything inside the crate is SI.

/// Ratio of specific heats for air, γ (paper's nomenclature: 1.4).
pub const GAMMA: f64 = 1.4;
/// Specific gas constant for dry air ℜ, J/(kg·K) (ICAO Doc 7488: 287.05287).
pub const GAS_CONSTANT_J_KG_K: f64 = 287.052_87;
/// Standard sea-level gravity (g_SL)_ISA, m/s² (ICAO; paper Appendix A).
pub const G_ISA_M_S2: f64 = 9.806_65;
/// ISA sea-level static pressure (p_SL)_ISA, Pa.
pub const P_SL_ISA_PA: f64 = 101_325.0;
/// ISA sea-level temperature (T_SL)_ISA, K.
pub const T_SL_ISA_K: f64 = 288.15;
/// ISA temperature lapse rate in the troposphere, K per geopotential metre.
pub const LAPSE_RATE_K_M: f64 = 0.006_5;
/// ISA tropopause geopotential height, m.
pub const TROPOPAUSE_HEIGHT_M: f64 = 11_000.0;
/// ISA tropopause temperature (T_TP)_ISA, K.
pub const T_TP_ISA_K: f64 = 216.65;
/// ISA tropopause pressure (p_TP)_ISA, Pa (ICAO Doc 7488: 22632.06 Pa at 11 km).
pub const P_TP_ISA_PA: f64 = 22_632.06;
/// Pressure ratio p/p_SL at the ISA tropopause (0.2233611); Eq. (50) switches at the
/// paper's rounding of it, 0.223363, which `atmosphere` keeps so as to follow the text.
pub const P_TP_RATIO: f64 = P_TP_ISA_PA / P_SL_ISA_PA;
/// ISA sea-level speed of sound (a_SL)_ISA = (γℜT_SL)^½, m/s (a test checks the digits).
pub const A_SL_ISA_M_S: f64 = 340.293_988;

/// Sutherland's law reference viscosity coefficient β_s, kg/(m·s·K^½) (ICAO Doc 7488).
pub const SUTHERLAND_BETA: f64 = 1.458e-6;
/// Sutherland's constant S, K (ICAO Doc 7488).
pub const SUTHERLAND_S_K: f64 = 110.4;

/// One foot in metres (exact, international foot).
pub const FOOT_M: f64 = 0.3048;
/// One knot in m/s (exact: 1852 m per hour).
pub const KNOT_M_S: f64 = 1852.0 / 3600.0;

/// Earth's angular velocity ω, rad/s (WGS 84).
pub const EARTH_ROTATION_RAD_S: f64 = 7.292_115e-5;
/// Equatorial radius r_E, m (paper Appendix A, after Eq. A4).
pub const EARTH_EQUATORIAL_RADIUS_M: f64 = 6_378_140.0;
/// Polar radius r_P, m (paper Appendix A, after Eq. A4).
pub const EARTH_POLAR_RADIUS_M: f64 = 6_356_750.0;

/// Default lower calorific value of the fuel, J/kg: 43.13 MJ/kg for Jet A-1.
/// The paper's nomenclature gives "~42 × 10⁶" as a round figure; 43.13 MJ/kg is the
/// value the authors' model was calibrated with and the usual Jet A-1 specification mean.
pub const LCV_JET_A1_J_KG: f64 = 43.13e6;

/// Default in-service deterioration multiplier on η_o, Eq. (66).
pub const DEFAULT_DETERIORATION_FACTOR: f64 = 0.975;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_of_sound_constant_matches_formula() {
        let a = (GAMMA * GAS_CONSTANT_J_KG_K * T_SL_ISA_K).sqrt();
        assert!((a - A_SL_ISA_M_S).abs() < 1e-6);
    }

    #[test]
    fn tropopause_ratio_matches_paper_rounding() {
        // Eq. (50) switches at 0.223363 (paper's rounding of 22632.06/101325 = 0.2233611).
        assert!((P_TP_RATIO - 0.223363).abs() < 3e-6);
    }
}
