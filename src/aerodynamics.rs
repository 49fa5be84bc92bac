//! The clean-configuration drag polar (Section 4): lift coefficient, Reynolds number,
//! skin friction, zero-lift drag, Oswald factor, wave drag and L/D.

use crate::aircraft::Aircraft;
use crate::constants::GAMMA;
use crate::math;
use std::f64::consts::PI;

/// Skin-friction law constants of Eq. (33): C_F = a / R^b.
pub const SKIN_FRICTION_A: f64 = 0.0269;
pub const SKIN_FRICTION_B: f64 = 0.14;
/// Drag-rise constant j₃ of Eq. (44).
pub const J_3: f64 = 40.0;

/// Lift (or any force) coefficient from force, Mach, pressure and area, Eq. (16)/(17).
#[inline(always)]
pub fn force_coefficient(
    force_n: f64,
    mach: f64,
    static_pressure_pa: f64,
    wing_area_m2: f64,
) -> f64 {
    force_n / (0.5 * GAMMA * static_pressure_pa * mach * mach * wing_area_m2)
}

/// Aircraft Reynolds number R^ac = S^½ γ p M / (μ a), Eq. (34).
#[inline(always)]
pub fn reynolds_number(
    reference_length_m: f64,
    mach: f64,
    static_pressure_pa: f64,
    speed_of_sound_m_s: f64,
    dynamic_viscosity_pa_s: f64,
) -> f64 {
    reference_length_m * GAMMA * static_pressure_pa * mach
        / (dynamic_viscosity_pa_s * speed_of_sound_m_s)
}

/// Mean skin-friction coefficient, Eq. (33).
#[inline(always)]
pub fn skin_friction_coefficient(reynolds_number: f64) -> f64 {
    // a·R^−b as exp(−b ln R), with the vectorisable exp and ln of `math` (a positive
    // finite Reynolds number keeps both arguments normal).
    SKIN_FRICTION_A * math::exp_normal(-SKIN_FRICTION_B * math::ln_normal(reynolds_number))
}

/// Everything the drag polar gives at one lift coefficient, Mach and Reynolds number.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct DragPolar {
    /// C_F^ac, Eq. (33).
    pub skin_friction_coefficient: f64,
    /// Cd₀ = ψ₀ C_F, Eq. (32).
    pub zero_lift_drag_coefficient: f64,
    /// Low-speed Oswald factor e_LS, Eq. (35) (× 1.075 with winglets).
    pub oswald_factor: f64,
    /// Lift-dependent drag factor K = 1/(π AR e_LS), Eq. (38).
    pub lift_dependent_drag_factor: f64,
    /// Crest-critical Mach number (M_CC)^ac, Eq. (41).
    pub crest_critical_mach: f64,
    /// Wave-drag variable X, Eq. (40).
    pub wave_drag_variable: f64,
    /// Wave-drag coefficient Cd_w, Eqs (42) and (44).
    pub wave_drag_coefficient: f64,
    /// Total airframe drag coefficient Cd, Eq. (39).
    pub drag_coefficient: f64,
    /// Lift-to-drag ratio, Eq. (45).
    pub lift_to_drag: f64,
}

/// Cd₀ and K for a Reynolds number, Eqs (32)–(38). Returns (C_F, Cd₀, e_LS, K).
#[inline(always)]
pub fn zero_lift_and_induced(aircraft: &Aircraft, reynolds_number: f64) -> (f64, f64, f64, f64) {
    let c_f = skin_friction_coefficient(reynolds_number);
    let cd_0 = aircraft.record.psi_0 * c_f;
    // Eq. (37): k₁ = 0.80 (1 − 0.53 cos Λ) Cd₀.
    let k_1 = 0.80 * (1.0 - 0.53 * aircraft.cos_sweep) * cd_0;
    // Eq. (35), with the winglet multiplier the tables require (see data/aircraft.csv).
    let pi_ar = PI * aircraft.aspect_ratio;
    let denominator = 1.03 + aircraft.delta_2 + pi_ar * k_1;
    let e_ls = aircraft.oswald_multiplier / denominator;
    // Eq. (38): K = 1/(π AR e_LS), written without e_LS so that K does not wait for it.
    // (A constant reciprocal: the batch loop computes it once, not per point.)
    let k = denominator * (1.0 / (pi_ar * aircraft.oswald_multiplier));
    (c_f, cd_0, e_ls, k)
}

/// Wave drag for a lift coefficient and Mach number, Eqs (40)–(44). Returns (M_CC, X, Cd_w).
#[inline(always)]
pub fn wave_drag(aircraft: &Aircraft, lift_coefficient: f64, mach: f64) -> (f64, f64, f64) {
    let r = &aircraft.record;
    let cos = aircraft.cos_sweep;
    let m_cc = r.m_tf - lift_coefficient * (0.10 / (cos * cos));
    let x = mach * cos / m_cc;
    let cos3 = cos * cos * cos;
    let cd_w = if x <= r.j_2 {
        0.0
    } else {
        let creep = r.j_1 * (x - r.j_2) * (x - r.j_2);
        if x <= aircraft.x_do {
            cos3 * creep // Eq. (42): drag creep
        } else {
            let d = x - aircraft.x_do;
            cos3 * (creep + J_3 * d * d * d * d) // Eq. (44): drag rise
        }
    };
    (m_cc, x, cd_w)
}

/// The complete drag polar at a lift coefficient, Mach and Reynolds number, Eq. (39).
#[inline(always)]
pub fn drag_polar(
    aircraft: &Aircraft,
    lift_coefficient: f64,
    mach: f64,
    reynolds_number: f64,
) -> DragPolar {
    let (c_f, cd_0, e_ls, k) = zero_lift_and_induced(aircraft, reynolds_number);
    let (m_cc, x, cd_w) = wave_drag(aircraft, lift_coefficient, mach);
    let cd = cd_0 + k * lift_coefficient * lift_coefficient + cd_w;
    DragPolar {
        skin_friction_coefficient: c_f,
        zero_lift_drag_coefficient: cd_0,
        oswald_factor: e_ls,
        lift_dependent_drag_factor: k,
        crest_critical_mach: m_cc,
        wave_drag_variable: x,
        wave_drag_coefficient: cd_w,
        drag_coefficient: cd,
        lift_to_drag: lift_coefficient / cd,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;

    #[test]
    fn skin_friction_at_design_reynolds_number() {
        // Eq. (33) at R = 5.59e7 (A320 design optimum).
        let c_f = skin_friction_coefficient(5.59e7);
        assert!((c_f - 0.0269 / 5.59e7f64.powf(0.14)).abs() < 1e-15);
        assert!((c_f - 0.0022137).abs() < 1e-7, "{c_f}");
    }

    #[test]
    fn wave_drag_regions_are_continuous() {
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let c_l = a.record.c_l_do;
        // No wave drag well below j₂; continuous across X_DO.
        assert_eq!(wave_drag(a, c_l, 0.5).2, 0.0);
        let cos = a.cos_sweep;
        let m_cc = a.record.m_tf - 0.1 * c_l / (cos * cos);
        let m_at_xdo = a.x_do * m_cc / cos;
        assert!((m_at_xdo - a.record.m_do).abs() < 1e-12);
        let below = wave_drag(a, c_l, m_at_xdo - 1e-9).2;
        let above = wave_drag(a, c_l, m_at_xdo + 1e-9).2;
        assert!((below - above).abs() < 1e-10);
        // Drag rise grows with the fourth power: at X_DO + 0.05 it adds j₃ 0.05⁴ cos³Λ.
        let m = (a.x_do + 0.05) * m_cc / cos;
        let (_, x, cd_w) = wave_drag(a, c_l, m);
        let creep = a.record.j_1 * (x - a.record.j_2).powi(2);
        assert!((cd_w - cos.powi(3) * (creep + 40.0 * 0.05f64.powi(4))).abs() < 1e-12);
    }

    #[test]
    fn winglets_raise_oswald_factor_by_7_5_percent() {
        let db = AircraftDatabase::embedded();
        let a = db.get("A20N").unwrap();
        let mut plain = a.clone();
        plain.oswald_multiplier = 1.0;
        let (_, _, e_w, _) = zero_lift_and_induced(a, 6e7);
        let (_, _, e_p, _) = zero_lift_and_induced(&plain, 6e7);
        assert!((e_w / e_p - 1.075).abs() < 1e-12);
    }
}
