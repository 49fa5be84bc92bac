//! Engine overall efficiency (Section 3, Appendix C), in-service deterioration (Eq. 66),
//! and the maximum continuous climb thrust from the throttle parameter (Eqs E3–E6).

use crate::air_data::total_temperature_ratio;
use crate::aircraft::Aircraft;
use crate::math;

/// Lower edge of the Eq. (24) fit in normalised thrust, Eq. (23).
pub const EQ24_MIN_NORMALISED_THRUST: f64 = 0.3;
/// Upper edge of the Eq. (24) fit in normalised thrust, Eq. (23).
pub const EQ24_MAX_NORMALISED_THRUST: f64 = 1.8;
/// Lowest Mach number for which Eqs (26)–(28) are fitted.
pub const MIN_ENGINE_MACH: f64 = 0.2;

/// Σ of Eq. (24): zero above M 0.4, 1.30 (0.4 − M) for 0.2 ≤ M ≤ 0.4, Eqs (25)–(26).
///
/// Below M 0.2 (outside the fit) Σ is held at its M 0.2 value, 0.26, and the point is
/// flagged by the caller.
#[inline(always)]
pub fn sigma(mach: f64) -> f64 {
    1.30 * (0.4 - mach.max(MIN_ENGINE_MACH)).max(0.0)
}

/// Normalised efficiency h₀ = η_o/(η_o)_B from normalised thrust τ = C_T/(C_T)_ηB.
///
/// * 0.3 ≤ τ ≤ 1.8: Eq. (24).
/// * 0 ≤ τ < 0.3: the Appendix C polynomial, Eqs (C1)–(C5), which joins Eq. (24) at 0.3.
/// * τ > 1.8: beyond the fit and beyond any engine's maximum rating (Eq. E3 with a
///   realistic throttle ratio stays below ~1.8); h₀ is held at its τ = 1.8 value so fuel
///   flow stays proportional to thrust, and the caller flags the point.
/// * τ ≤ 0: no propulsive efficiency (returns 0).
#[inline(always)]
pub fn normalised_efficiency(normalised_thrust: f64, sigma: f64) -> f64 {
    let tau = normalised_thrust;
    if tau <= 0.0 {
        0.0
    } else if tau < EQ24_MIN_NORMALISED_THRUST {
        let [h1, h2, h3] = appendix_c_coefficients(sigma);
        tau * (h1 + tau * (h2 + tau * h3))
    } else {
        let u = tau.min(EQ24_MAX_NORMALISED_THRUST) - 1.0;
        let u2 = u * u;
        (1.0 - 0.43 * u2) * (1.0 + sigma * u2)
    }
}

/// The coefficients h₁, h₂, h₃ of the Appendix C polynomial (Eqs C3–C5) at a Σ: the
/// same expressions as in [`normalised_efficiency`], computed once per point by the
/// mass-loss iteration rather than once per step.
#[inline(always)]
pub fn appendix_c_coefficients(sigma: f64) -> [f64; 3] {
    [
        6.560 * (1.0 + 0.8244 * sigma),
        -19.43 * (1.0 + 1.053 * sigma),
        21.11 * (1.0 + 1.063 * sigma),
    ]
}

/// h₀ of [`normalised_efficiency`] and its slope dh₀/dτ, for Newton's method on the
/// mass-loss term of Eq. (13). h₀ is computed by the same expressions, so it is
/// bit-identical to `normalised_efficiency`.
#[inline(always)]
pub fn normalised_efficiency_with_slope(normalised_thrust: f64, sigma: f64) -> (f64, f64) {
    normalised_efficiency_with_slope_from(normalised_thrust, sigma, appendix_c_coefficients(sigma))
}

/// [`normalised_efficiency_with_slope`] with the Appendix C coefficients of
/// [`appendix_c_coefficients`] given (same bits).
#[inline(always)]
pub fn normalised_efficiency_with_slope_from(
    normalised_thrust: f64,
    sigma: f64,
    [h1, h2, h3]: [f64; 3],
) -> (f64, f64) {
    let tau = normalised_thrust;
    if tau <= 0.0 {
        (0.0, 0.0)
    } else if tau < EQ24_MIN_NORMALISED_THRUST {
        (
            tau * (h1 + tau * (h2 + tau * h3)),
            h1 + tau * (2.0 * h2 + tau * 3.0 * h3),
        )
    } else {
        // Beyond τ = 1.8 held at its value there, slope 0 (see `normalised_efficiency`,
        // whose expressions these are): one polynomial for both cases.
        let (h0, slope) = eq24_efficiency_with_slope(tau.min(EQ24_MAX_NORMALISED_THRUST), sigma);
        (
            h0,
            if tau <= EQ24_MAX_NORMALISED_THRUST {
                slope
            } else {
                0.0
            },
        )
    }
}

/// h₀ and dh₀/dτ of Eq. (24) alone, for 0.3 ≤ τ ≤ 1.8: there the bits of
/// [`normalised_efficiency_with_slope_from`], without its selects between the cases
/// (the mass-loss iteration uses it when every point of a chunk is in that range).
#[inline(always)]
pub fn eq24_efficiency_with_slope(normalised_thrust: f64, sigma: f64) -> (f64, f64) {
    let u = normalised_thrust - 1.0;
    let u2 = u * u;
    let a = 1.0 - 0.43 * u2;
    let b = 1.0 + sigma * u2;
    (a * b, 2.0 * u * (sigma * a - 0.43 * b))
}

/// h₁ = (η_o)_B/(η_o)_DO = (M/M_DO)^η₂, Eq. (27).
#[inline(always)]
pub fn best_efficiency_ratio(aircraft: &Aircraft, mach: f64) -> f64 {
    // x^η₂ as exp(η₂ ln x), with the vectorisable exp and ln of `math` (a positive
    // Mach number keeps both arguments normal).
    math::exp_normal(aircraft.eta_2 * math::ln_normal(mach * (1.0 / aircraft.record.m_do)))
}

/// h₂ = (C_T)_ηB/(C_T)_DO, Eq. (28).
#[inline(always)]
pub fn best_thrust_ratio(aircraft: &Aircraft, mach: f64) -> f64 {
    let m_do = aircraft.record.m_do;
    // Constant factors as one (hoisted out of batch loops): one division per point.
    (1.0 + 0.55 * mach) * (m_do * m_do / (1.0 + 0.55 * m_do)) / (mach * mach)
}

/// Overall efficiency η_o before deterioration, with its normalising values.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Efficiency {
    /// (η_o)_B, Eq. (27).
    pub best_efficiency: f64,
    /// (C_T)_ηB, Eq. (28).
    pub thrust_coefficient_at_best_efficiency: f64,
    /// τ = C_T/(C_T)_ηB, Eq. (22).
    pub normalised_thrust: f64,
    /// η_o = h₀ (η_o)_B, Eq. (24) or (C1).
    pub overall_efficiency: f64,
}

/// The engine's normalising values at one Mach number, Eqs (26)–(28): computed once per
/// point so that iterating on the thrust costs only Eq. (24).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineAtMach {
    /// (η_o)_B, Eq. (27).
    pub best_efficiency: f64,
    /// (C_T)_ηB, Eq. (28).
    pub thrust_coefficient_at_best_efficiency: f64,
    /// Σ, Eq. (26).
    pub sigma: f64,
}

impl EngineAtMach {
    #[inline(always)]
    pub fn new(aircraft: &Aircraft, mach: f64) -> Self {
        EngineAtMach {
            best_efficiency: aircraft.record.eta_o_do * best_efficiency_ratio(aircraft, mach),
            thrust_coefficient_at_best_efficiency: aircraft.record.c_t_do
                * best_thrust_ratio(aircraft, mach),
            sigma: sigma(mach),
        }
    }

    /// Overall efficiency and dη_o/dτ at a normalised thrust τ = C_T/(C_T)_ηB (Eq. 22).
    #[inline(always)]
    pub fn efficiency_with_slope(&self, normalised_thrust: f64) -> (Efficiency, f64) {
        let tau = normalised_thrust;
        let (h0, slope) = normalised_efficiency_with_slope(tau, self.sigma);
        (
            Efficiency {
                best_efficiency: self.best_efficiency,
                thrust_coefficient_at_best_efficiency: self.thrust_coefficient_at_best_efficiency,
                normalised_thrust: tau,
                overall_efficiency: self.best_efficiency * h0,
            },
            self.best_efficiency * slope,
        )
    }

    /// Overall efficiency for a total thrust coefficient, Eqs (22)–(24) and (C1).
    #[inline(always)]
    pub fn efficiency(&self, thrust_coefficient: f64) -> Efficiency {
        let tau = thrust_coefficient / self.thrust_coefficient_at_best_efficiency;
        Efficiency {
            best_efficiency: self.best_efficiency,
            thrust_coefficient_at_best_efficiency: self.thrust_coefficient_at_best_efficiency,
            normalised_thrust: tau,
            overall_efficiency: self.best_efficiency * normalised_efficiency(tau, self.sigma),
        }
    }
}

/// Overall efficiency for a total thrust coefficient at a Mach number, Eqs (22)–(29).
#[inline]
pub fn overall_efficiency(aircraft: &Aircraft, thrust_coefficient: f64, mach: f64) -> Efficiency {
    EngineAtMach::new(aircraft, mach).efficiency(thrust_coefficient)
}

/// Throttle parameter T_R at a turbine entry temperature, Eq. (E4).
#[inline]
pub fn throttle_parameter(
    aircraft: &Aircraft,
    turbine_entry_temperature_k: f64,
    air_temperature_k: f64,
    mach: f64,
) -> f64 {
    let r = &aircraft.record;
    let dm = mach - r.m_ec;
    (turbine_entry_temperature_k / air_temperature_k)
        / (r.tr_ec * (1.0 - 0.53 * dm * dm) * total_temperature_ratio(mach))
}

/// Maximum continuous climb thrust coefficient (C_T)_MCC, Eqs (E3), (E4) and (E6).
///
/// `throttle_multiplier` scales T_R (1.0 normally; 1.2 for footnote 12's relaxed
/// filtering of recorded data).
#[inline]
pub fn max_climb_thrust_coefficient(
    aircraft: &Aircraft,
    air_temperature_k: f64,
    mach: f64,
    throttle_multiplier: f64,
) -> f64 {
    let t_r = throttle_multiplier
        * throttle_parameter(aircraft, aircraft.record.tet_mcc_k, air_temperature_k, mach);
    // Eq. (E3): C_T/(C_T)_ηB = 1 + 2.5 (T_R − 1); Eq. (28) gives (C_T)_ηB.
    aircraft.record.c_t_do * best_thrust_ratio(aircraft, mach) * (1.0 + 2.5 * (t_r - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;

    /// Eq. (24) and its first two derivatives in τ, for the join test.
    fn eq24(tau: f64, s: f64) -> (f64, f64, f64) {
        let u = tau - 1.0;
        let a = 1.0 - 0.43 * u * u;
        let b = 1.0 + s * u * u;
        let da = -0.86 * u;
        let db = 2.0 * s * u;
        (
            a * b,
            da * b + a * db,
            -0.86 * b + 2.0 * da * db + a * 2.0 * s,
        )
    }

    fn c1(tau: f64, s: f64) -> (f64, f64, f64) {
        let h1 = 6.560 * (1.0 + 0.8244 * s);
        let h2 = -19.43 * (1.0 + 1.053 * s);
        let h3 = 21.11 * (1.0 + 1.063 * s);
        (
            h1 * tau + h2 * tau * tau + h3 * tau.powi(3),
            h1 + 2.0 * h2 * tau + 3.0 * h3 * tau * tau,
            2.0 * h2 + 6.0 * h3 * tau,
        )
    }

    #[test]
    fn appendix_c_joins_eq24_at_0_3() {
        // The printed coefficients are rounded to 4 figures; the join holds to that.
        for &s in &[0.0, 0.13, 0.26] {
            let (v24, d24, dd24) = eq24(0.3, s);
            let (vc, dc, ddc) = c1(0.3, s);
            assert!((vc - v24).abs() / v24 < 2e-4, "value Σ={s}: {vc} {v24}");
            assert!(
                (dc - d24).abs() / d24.abs() < 2e-3,
                "slope Σ={s}: {dc} {d24}"
            );
            assert!(
                (ddc - dd24).abs() / dd24.abs() < 1e-2,
                "curvature Σ={s}: {ddc} {dd24}"
            );
            // And the implementation uses them on either side.
            assert!(
                (normalised_efficiency(0.2999999, s) - normalised_efficiency(0.3, s)).abs() < 1e-3
            );
        }
        assert_eq!(normalised_efficiency(0.0, 0.0), 0.0);
    }

    #[test]
    fn eq24_peak_and_sigma() {
        assert_eq!(normalised_efficiency(1.0, 0.0), 1.0);
        // Eq. (24) at τ = 1.5, M > 0.4: 1 − 0.43·0.25.
        assert!((normalised_efficiency(1.5, sigma(0.6)) - 0.8925).abs() < 1e-12);
        assert!((sigma(0.3) - 0.13).abs() < 1e-12);
        assert_eq!(sigma(0.5), 0.0);
        assert!((sigma(0.1) - 0.26).abs() < 1e-12);
        // Held beyond 1.8.
        assert_eq!(
            normalised_efficiency(2.2, 0.0),
            normalised_efficiency(1.8, 0.0)
        );
    }

    #[test]
    fn slope_is_the_derivative_and_value_is_unchanged() {
        // Central differences with h = 1e-6 are good to ~1e-9 on these polynomials.
        for &s in &[0.0, 0.13, 0.26] {
            for &tau in &[0.01, 0.1, 0.25, 0.31, 0.7, 1.0, 1.3, 1.79, 2.5] {
                let (h0, slope) = normalised_efficiency_with_slope(tau, s);
                assert_eq!(h0, normalised_efficiency(tau, s), "τ={tau} Σ={s}");
                let h = 1e-6;
                let fd = (normalised_efficiency(tau + h, s) - normalised_efficiency(tau - h, s))
                    / (2.0 * h);
                assert!((slope - fd).abs() < 1e-7, "τ={tau} Σ={s}: {slope} vs {fd}");
            }
        }
        assert_eq!(normalised_efficiency_with_slope(-0.1, 0.0), (0.0, 0.0));
    }

    #[test]
    fn design_optimum_normalisation() {
        let a = AircraftDatabase::embedded().get("B738").unwrap();
        let e = overall_efficiency(a, a.record.c_t_do, a.record.m_do);
        assert!((e.overall_efficiency - a.record.eta_o_do).abs() < 1e-15);
        assert!((e.normalised_thrust - 1.0).abs() < 1e-15);
        // η₂ = 0.65 (1 − 0.035·5.1) for the B738.
        assert!((a.eta_2 - 0.65 * (1.0 - 0.035 * 5.1)).abs() < 1e-15);
    }

    #[test]
    fn max_climb_thrust_is_plausible_for_a320_cruise() {
        // A320 at FL350 ISA (218.8 K), M0.78: (C_T)_MCC ≈ 0.042 from Eq. (E6) by hand.
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let c_t = max_climb_thrust_coefficient(a, 218.81, 0.78, 1.0);
        assert!((c_t - 0.0422).abs() < 5e-4, "{c_t}");
    }
}
