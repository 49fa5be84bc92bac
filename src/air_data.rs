//! Air data (Appendix B): impact pressure, Mach, calibrated, equivalent and true airspeed.
//!
//! All relations are the isentropic subsonic ones of the paper (M < 1); CAS is defined
//! at ISA sea level (Eq. B5).

use crate::atmosphere::speed_of_sound_m_s;
use crate::constants::*;

const EXPONENT: f64 = GAMMA / (GAMMA - 1.0);
const HALF_GAMMA_MINUS_1: f64 = (GAMMA - 1.0) / 2.0;

/// Impact pressure p_i = p0 − p from Mach and static pressure, Eq. (B1), Pa.
#[inline]
pub fn impact_pressure_pa(mach: f64, static_pressure_pa: f64) -> f64 {
    static_pressure_pa * ((1.0 + HALF_GAMMA_MINUS_1 * mach * mach).powf(EXPONENT) - 1.0)
}

/// Mach number from impact and static pressure, Eq. (B2).
#[inline]
pub fn mach_from_impact_pressure(impact_pressure_pa: f64, static_pressure_pa: f64) -> f64 {
    ((2.0 / (GAMMA - 1.0))
        * ((impact_pressure_pa / static_pressure_pa + 1.0).powf(1.0 / EXPONENT) - 1.0))
        .sqrt()
}

/// Static temperature from total temperature and Mach, Eq. (B3), K.
#[inline]
pub fn static_from_total_temperature_k(total_temperature_k: f64, mach: f64) -> f64 {
    total_temperature_k / (1.0 + HALF_GAMMA_MINUS_1 * mach * mach)
}

/// Total-to-static temperature ratio, Eq. (E5).
#[inline]
pub fn total_temperature_ratio(mach: f64) -> f64 {
    1.0 + HALF_GAMMA_MINUS_1 * mach * mach
}

/// True airspeed V = M (γℜT)^½, Eq. (B4), m/s.
#[inline]
pub fn true_airspeed_m_s(mach: f64, air_temperature_k: f64) -> f64 {
    mach * speed_of_sound_m_s(air_temperature_k)
}

/// Mach number from true airspeed and temperature, Eq. (B4) inverted.
#[inline]
pub fn mach_from_true_airspeed(true_airspeed_m_s: f64, air_temperature_k: f64) -> f64 {
    true_airspeed_m_s / speed_of_sound_m_s(air_temperature_k)
}

/// Impact pressure for a calibrated airspeed, Eq. (B5), Pa.
#[inline]
pub fn impact_pressure_from_cas_pa(calibrated_airspeed_m_s: f64) -> f64 {
    let r = calibrated_airspeed_m_s / A_SL_ISA_M_S;
    P_SL_ISA_PA * ((1.0 + HALF_GAMMA_MINUS_1 * r * r).powf(EXPONENT) - 1.0)
}

/// Calibrated airspeed from impact pressure, Eq. (B6), m/s.
#[inline]
pub fn cas_from_impact_pressure_m_s(impact_pressure_pa: f64) -> f64 {
    A_SL_ISA_M_S
        * ((2.0 / (GAMMA - 1.0))
            * ((impact_pressure_pa / P_SL_ISA_PA + 1.0).powf(1.0 / EXPONENT) - 1.0))
            .sqrt()
}

/// Calibrated airspeed from Mach and static pressure (Eqs B1 and B6), m/s.
#[inline]
pub fn cas_from_mach_m_s(mach: f64, static_pressure_pa: f64) -> f64 {
    cas_from_impact_pressure_m_s(impact_pressure_pa(mach, static_pressure_pa))
}

/// Mach from calibrated airspeed and static pressure (Eqs B5 and B2).
#[inline]
pub fn mach_from_cas(calibrated_airspeed_m_s: f64, static_pressure_pa: f64) -> f64 {
    mach_from_impact_pressure(
        impact_pressure_from_cas_pa(calibrated_airspeed_m_s),
        static_pressure_pa,
    )
}

/// Equivalent airspeed from Mach and static pressure, exact form of Eq. (B7):
/// (γ/2) p M² = (γ/2) p_SL (V_EAS/a_SL)², m/s.
#[inline]
pub fn eas_from_mach_m_s(mach: f64, static_pressure_pa: f64) -> f64 {
    A_SL_ISA_M_S * mach * (static_pressure_pa / P_SL_ISA_PA).sqrt()
}

/// Mach from equivalent airspeed and static pressure (Eq. B7 inverted).
#[inline]
pub fn mach_from_eas(equivalent_airspeed_m_s: f64, static_pressure_pa: f64) -> f64 {
    equivalent_airspeed_m_s / A_SL_ISA_M_S / (static_pressure_pa / P_SL_ISA_PA).sqrt()
}

/// Dynamic pressure q = (γ/2) p M², Pa (Eqs 16, 59, B7).
#[inline]
pub fn dynamic_pressure_pa(mach: f64, static_pressure_pa: f64) -> f64 {
    0.5 * GAMMA * static_pressure_pa * mach * mach
}

/// The series compressibility factor f(M) = p_i/q of Eq. (B7) (approximate).
#[inline]
pub fn impact_to_dynamic_pressure_series(mach: f64) -> f64 {
    let m2 = mach * mach;
    1.0 + m2 / 4.0 + (2.0 - GAMMA) * m2 * m2 / 24.0
}

/// Approximate Mach from impact and static pressure, Eq. (B8) (series form of B7).
#[inline]
pub fn mach_from_impact_pressure_approx(impact_pressure_pa: f64, static_pressure_pa: f64) -> f64 {
    (2.0 * ((2.0 / GAMMA * impact_pressure_pa / static_pressure_pa + 1.0).sqrt() - 1.0)).sqrt()
}

/// One airspeed, given in any of the four ways the air data system reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Airspeed {
    Mach(f64),
    TrueAirspeedMS(f64),
    CalibratedAirspeedMS(f64),
    EquivalentAirspeedMS(f64),
}

impl Airspeed {
    /// The Mach number of this airspeed at a static pressure and air temperature
    /// (Eq. B4 for TAS, B5 and B2 for CAS, B7 for EAS).
    #[inline]
    pub fn mach(self, static_pressure_pa: f64, air_temperature_k: f64) -> f64 {
        match self {
            Airspeed::Mach(m) => m,
            Airspeed::TrueAirspeedMS(v) => mach_from_true_airspeed(v, air_temperature_k),
            Airspeed::CalibratedAirspeedMS(v) => mach_from_cas(v, static_pressure_pa),
            Airspeed::EquivalentAirspeedMS(v) => mach_from_eas(v, static_pressure_pa),
        }
    }

    /// The value as given (Mach, or m/s).
    pub fn value(self) -> f64 {
        match self {
            Airspeed::Mach(v)
            | Airspeed::TrueAirspeedMS(v)
            | Airspeed::CalibratedAirspeedMS(v)
            | Airspeed::EquivalentAirspeedMS(v) => v,
        }
    }

    /// The input's name: `mach`, `true_airspeed_m_s`, `calibrated_airspeed_m_s` or
    /// `equivalent_airspeed_m_s`.
    pub fn field(self) -> &'static str {
        match self {
            Airspeed::Mach(_) => "mach",
            Airspeed::TrueAirspeedMS(_) => "true_airspeed_m_s",
            Airspeed::CalibratedAirspeedMS(_) => "calibrated_airspeed_m_s",
            Airspeed::EquivalentAirspeedMS(_) => "equivalent_airspeed_m_s",
        }
    }
}

/// All four speeds of one flight condition, m/s and Mach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Airspeeds {
    pub mach: f64,
    pub true_airspeed_m_s: f64,
    pub calibrated_airspeed_m_s: f64,
    pub equivalent_airspeed_m_s: f64,
}

impl Airspeeds {
    /// Every airspeed from Mach at a static pressure and air temperature.
    pub fn from_mach(mach: f64, static_pressure_pa: f64, air_temperature_k: f64) -> Self {
        Airspeeds {
            mach,
            true_airspeed_m_s: true_airspeed_m_s(mach, air_temperature_k),
            calibrated_airspeed_m_s: cas_from_mach_m_s(mach, static_pressure_pa),
            equivalent_airspeed_m_s: eas_from_mach_m_s(mach, static_pressure_pa),
        }
    }

    /// Every airspeed from any one of them at a static pressure and air temperature.
    pub fn from_speed(speed: Airspeed, static_pressure_pa: f64, air_temperature_k: f64) -> Self {
        let mach = speed.mach(static_pressure_pa, air_temperature_k);
        Self::from_mach(mach, static_pressure_pa, air_temperature_k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::pressure_from_flight_level;

    #[test]
    fn cas_equals_tas_at_isa_sea_level() {
        let v = 120.0;
        let m = v / A_SL_ISA_M_S;
        assert!((cas_from_mach_m_s(m, P_SL_ISA_PA) - v).abs() < 1e-9);
        assert!((eas_from_mach_m_s(m, P_SL_ISA_PA) - v).abs() < 1e-9);
    }

    #[test]
    fn mach_impact_pressure_round_trip() {
        for &m in &[0.1, 0.4, 0.78, 0.95] {
            let p = 23_842.0;
            let back = mach_from_impact_pressure(impact_pressure_pa(m, p), p);
            assert!((back - m).abs() < 1e-12);
            let cas = cas_from_mach_m_s(m, p);
            assert!((mach_from_cas(cas, p) - m).abs() < 1e-12);
            let eas = eas_from_mach_m_s(m, p);
            assert!((mach_from_eas(eas, p) - m).abs() < 1e-12);
        }
    }

    #[test]
    fn known_crossover_250_kt_at_fl100() {
        // 250 kt CAS at FL100 ISA is M ≈ 0.4523 and ≈ 288.7 kt TAS (standard tables).
        let p = pressure_from_flight_level(100.0);
        let m = mach_from_cas(250.0 * KNOT_M_S, p);
        assert!((m - 0.4523).abs() < 3e-4, "{m}");
        let tas = true_airspeed_m_s(m, 268.338) / KNOT_M_S;
        assert!((tas - 288.7).abs() < 0.5, "{tas}");
    }

    #[test]
    fn series_factor_is_close_to_exact_ratio() {
        // Eq. (B7): p_i/q ≈ 1 + M²/4 + (2−γ)M⁴/24, good to ~1e-4 at M0.8.
        let m: f64 = 0.8;
        let exact = impact_pressure_pa(m, 1.0) / dynamic_pressure_pa(m, 1.0);
        assert!((impact_to_dynamic_pressure_series(m) - exact).abs() < 5e-4);
    }

    #[test]
    fn every_speed_converts_to_the_others() {
        let p = pressure_from_flight_level(350.0);
        let t = 230.0;
        let a = Airspeeds::from_mach(0.8, p, t);
        for s in [
            Airspeed::TrueAirspeedMS(a.true_airspeed_m_s),
            Airspeed::CalibratedAirspeedMS(a.calibrated_airspeed_m_s),
            Airspeed::EquivalentAirspeedMS(a.equivalent_airspeed_m_s),
        ] {
            let b = Airspeeds::from_speed(s, p, t);
            assert!((b.mach - 0.8).abs() < 1e-12, "{s:?}");
        }
        // CAS > EAS at altitude (compressibility), TAS > both.
        assert!(a.calibrated_airspeed_m_s > a.equivalent_airspeed_m_s);
        assert!(a.true_airspeed_m_s > a.calibrated_airspeed_m_s);
        // Eq. (B8) is a good approximation at M0.8 (< 1 %).
        let approx = mach_from_impact_pressure_approx(impact_pressure_pa(0.8, p), p);
        assert!((approx - 0.8).abs() < 0.008, "{approx}");
    }

    #[test]
    fn total_temperature() {
        assert!((static_from_total_temperature_k(250.0 * 1.2, 1.0) - 250.0).abs() < 1e-9);
    }
}
