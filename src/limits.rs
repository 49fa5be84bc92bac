//! The operating envelope (Section 5, Appendices D and E): manoeuvre (buffet) boundary,
//! aerodynamic ceiling, maximum climb thrust and service ceiling, cabin-pressure limit,
//! maximum operating speed and the 250 kt ATC limit, and a check of one flight state.
//!
//! Pressures are the primary quantity (the paper's boundaries are pressure ratios);
//! flight levels follow from Eqs (50)–(51).

use crate::aerodynamics::{drag_polar, reynolds_number, zero_lift_and_induced};
use crate::air_data::{
    cas_from_mach_m_s, eas_from_mach_m_s, impact_pressure_from_cas_pa, total_temperature_ratio,
};
use crate::aircraft::Aircraft;
use crate::atmosphere::{
    dynamic_viscosity_pa_s, flight_level_from_pressure, pressure_from_flight_level,
    speed_of_sound_m_s, Atmosphere,
};
use crate::constants::*;
use crate::engine::max_climb_thrust_coefficient;
use crate::error::{check_range, ModelError};
use crate::flags::LimitFlags;
use crate::lanes::PointLanes;
use crate::performance::{
    FlightState, PointResult, CLEAN_CONFIGURATION_MIN_FL, LOW_SPEED_MAX_LIFT_RATIO,
};

/// Residual rate of climb that defines the service ceiling: 300 ft/min, m/s (Eq. 55).
pub const SERVICE_CEILING_CLIMB_RATE_M_S: f64 = 300.0 * FOOT_M / 60.0;
/// Footnote 12: the low-speed (C_L)_mu/(C_L)_DO and the throttle ratio are raised by
/// 20 % when filtering recorded data.
pub const RELAXATION_FACTOR: f64 = 1.2;
/// ATC speed limit below FL100: 250 kt CAS (Eq. 64).
pub const ATC_SPEED_LIMIT_CAS_M_S: f64 = 250.0 * KNOT_M_S;

/// How far (relative) from the impact pressure of 250 kt CAS [`check_envelope_lanes`]
/// decides the 250-kt test from its power-free impact pressure: far above that form's
/// error (a few ulps over the M² of p_i ≈ 0.7 p M², i.e. < 1e-12 down to M = 0.01)
/// and the rounding of the exact test's two powers.
const ATC_TEST_MARGIN: f64 = 1e-9;
/// The flight level below which the ATC speed limit applies.
pub const ATC_SPEED_LIMIT_BELOW_FL: f64 = 100.0;

/// Highest and lowest flight levels searched for ceilings (the model's pressure range).
pub const SERVICE_CEILING_SEARCH_MAX_FL: f64 = 650.0;
const SEARCH_MAX_FL: f64 = SERVICE_CEILING_SEARCH_MAX_FL;

/// Largest |ISA deviation| of an envelope: ±60 K keeps every flight level from 0 to 650
/// inside the model's 150–350 K temperature range.
pub const ENVELOPE_MAX_ISA_DEVIATION_K: f64 = 60.0;

/// Checks an envelope's ISA deviation (named in the error).
pub fn check_envelope_isa_deviation(isa_deviation_k: f64) -> Result<f64, ModelError> {
    check_range(
        "isa_deviation_k",
        isa_deviation_k,
        -ENVELOPE_MAX_ISA_DEVIATION_K,
        ENVELOPE_MAX_ISA_DEVIATION_K,
        "-60 to 60 K",
    )
}

/// A point in Mach–pressure space.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct EnvelopePoint {
    pub mach: f64,
    pub static_pressure_pa: f64,
    pub flight_level: f64,
}

impl EnvelopePoint {
    fn at_pressure(mach: f64, static_pressure_pa: f64) -> Self {
        EnvelopePoint {
            mach,
            static_pressure_pa,
            flight_level: flight_level_from_pressure(static_pressure_pa),
        }
    }
}

/// The design optimum of an aircraft: 0.8 MTOM, M_DO, ISA, pressure from Eq. (48).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DesignOptimum {
    pub mass_kg: f64,
    pub point: EnvelopePoint,
}

/// Eq. (48): (p∞)_DO = (p_TP)_ISA · 0.80 ψ₆/(C_L)_DO, with mass 0.8 MTOM and M = M_DO.
pub fn design_optimum(aircraft: &Aircraft) -> DesignOptimum {
    let r = &aircraft.record;
    DesignOptimum {
        mass_kg: 0.8 * aircraft.mtom_kg,
        point: EnvelopePoint::at_pressure(r.m_do, P_TP_ISA_PA * 0.80 * r.psi_6 / r.c_l_do),
    }
}

/// Normalised maximum usable lift (C_L)_mu/(C_L)_DO at a Mach number, Eqs (D1)–(D4),
/// for a low-speed ratio `low_speed_ratio` (Eq. D5, nominally 1.8).
///
/// Above M_MO/M_DO (outside Eq. D4) the cubic is continued; speeds there are flagged by
/// the speed limit anyway.
pub fn max_usable_lift_ratio(aircraft: &Aircraft, mach: f64, low_speed_ratio: f64) -> f64 {
    let x = mach / aircraft.record.m_do;
    let shape = if x < 0.7 {
        1.00 + 0.089 * x - 0.603 * x * x
    } else {
        7.373 - 23.479 * x + 27.713 * x * x - 10.935 * x * x * x
    };
    low_speed_ratio * shape
}

/// Maximum operating equivalent airspeed from M_MO, Eq. (63), m/s.
pub fn max_operating_eas_m_s(aircraft: &Aircraft) -> f64 {
    0.57 * (aircraft.record.m_mo + 0.10) * A_SL_ISA_M_S
}

/// The envelope of one aircraft at one mass in one atmosphere.
#[derive(Debug, Clone, Copy)]
pub struct Envelope<'a> {
    aircraft: &'a Aircraft,
    mass_kg: f64,
    atmosphere: Atmosphere,
    low_speed_lift_ratio: f64,
    throttle_multiplier: f64,
}

impl<'a> Envelope<'a> {
    /// The nominal envelope (no relaxation).
    pub fn new(
        aircraft: &'a Aircraft,
        mass_kg: f64,
        atmosphere: Atmosphere,
    ) -> Result<Self, ModelError> {
        aircraft.check_mass(mass_kg)?;
        check_envelope_isa_deviation(atmosphere.isa_deviation_k)?;
        Ok(Envelope {
            aircraft,
            mass_kg,
            atmosphere,
            low_speed_lift_ratio: LOW_SPEED_MAX_LIFT_RATIO,
            throttle_multiplier: 1.0,
        })
    }

    /// Footnote 12's relaxed envelope for filtering recorded data: (C_L)_mu/(C_L)_DO at
    /// low speed and the throttle ratio T_R both raised by 20 %.
    pub fn relaxed(mut self) -> Self {
        self.low_speed_lift_ratio = LOW_SPEED_MAX_LIFT_RATIO * RELAXATION_FACTOR;
        self.throttle_multiplier = RELAXATION_FACTOR;
        self
    }

    pub fn aircraft(&self) -> &Aircraft {
        self.aircraft
    }
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }
    pub fn atmosphere(&self) -> Atmosphere {
        self.atmosphere
    }

    fn mtom_ratio(&self) -> f64 {
        self.aircraft.mtom_kg / self.mass_kg
    }

    fn p_do(&self) -> f64 {
        design_optimum(self.aircraft).point.static_pressure_pa
    }

    /// Minimum static pressure on the 1.3 g manoeuvre boundary, Eq. (47), Pa.
    pub fn manoeuvre_min_pressure_pa(&self, mach: f64) -> f64 {
        let x = mach / self.aircraft.record.m_do;
        let ratio = max_usable_lift_ratio(self.aircraft, mach, self.low_speed_lift_ratio);
        self.p_do() / (0.8 * ratio * self.mtom_ratio() * x * x)
    }

    /// Highest flight level on the manoeuvre boundary at a Mach number (Eqs 47, 50–51).
    pub fn manoeuvre_max_flight_level(&self, mach: f64) -> f64 {
        flight_level_from_pressure(self.manoeuvre_min_pressure_pa(mach))
    }

    /// The aerodynamic ceiling from the approximations Eqs (52)–(53).
    pub fn aerodynamic_ceiling_approx(&self) -> EnvelopePoint {
        let r = &self.aircraft.record;
        let ratio = 0.544 * (self.low_speed_lift_ratio) * self.mtom_ratio();
        EnvelopePoint::at_pressure(1.035 * r.m_do, self.p_do() / ratio)
    }

    /// The aerodynamic ceiling found exactly from Eqs (D3)–(D4) and (47): the Mach number
    /// where (M/M_DO)² (C_L)_mu/(C_L)_DO is greatest.
    pub fn aerodynamic_ceiling(&self) -> EnvelopePoint {
        let x = aerodynamic_ceiling_mach_ratio();
        let mach = x * self.aircraft.record.m_do;
        EnvelopePoint::at_pressure(mach, self.manoeuvre_min_pressure_pa(mach))
    }

    /// Maximum continuous climb thrust at a Mach number and flight level, Eq. (E6), N.
    pub fn max_climb_thrust_n(&self, mach: f64, flight_level: f64) -> f64 {
        let p = pressure_from_flight_level(flight_level);
        let t = self.atmosphere.temperature_k(flight_level);
        let c_t = max_climb_thrust_coefficient(self.aircraft, t, mach, self.throttle_multiplier);
        c_t * 0.5 * GAMMA * p * mach * mach * self.aircraft.record.wing_area_m2
    }

    /// Residual rate of climb at maximum continuous climb thrust in level, constant-speed
    /// flight, Eq. (54)/(E1): M a (C_T,MCC − Cd)/C_L, m/s, with the full drag polar.
    pub fn residual_climb_rate_m_s(&self, mach: f64, flight_level: f64) -> f64 {
        let ac = self.aircraft;
        let p = pressure_from_flight_level(flight_level);
        let t = self.atmosphere.temperature_k(flight_level);
        let a = speed_of_sound_m_s(t);
        let q_s = 0.5 * GAMMA * p * mach * mach * ac.record.wing_area_m2;
        let c_l = self.mass_kg * G_ISA_M_S2 / q_s;
        let re = reynolds_number(ac.reference_length_m, mach, p, a, dynamic_viscosity_pa_s(t));
        let cd = drag_polar(ac, c_l, mach, re).drag_coefficient;
        let c_t = max_climb_thrust_coefficient(ac, t, mach, self.throttle_multiplier);
        mach * a * (c_t - cd) / c_l
    }

    /// Service ceiling at a Mach number: the highest flight level where the residual climb
    /// rate is 300 ft/min — the exact, iterative solution of Eq. (55)/(E2) with the full
    /// polar and (C_T)_MCC of Eq. (E6). `None` if the aircraft cannot reach 300 ft/min
    /// anywhere from FL 0 to FL 650 at this Mach number; exactly `SERVICE_CEILING_SEARCH_MAX_FL`
    /// (650) if it still can at FL 650, i.e. the ceiling is at or above the model's range.
    pub fn service_ceiling_flight_level(&self, mach: f64) -> Option<f64> {
        let f = |fl: f64| self.residual_climb_rate_m_s(mach, fl) - SERVICE_CEILING_CLIMB_RATE_M_S;
        if f(SEARCH_MAX_FL) >= 0.0 {
            return Some(SEARCH_MAX_FL);
        }
        // Scan down for the highest level that still climbs, then bisect.
        let mut hi = SEARCH_MAX_FL;
        let mut lo = hi - 10.0;
        while f(lo) < 0.0 {
            hi = lo;
            lo -= 10.0;
            if lo < 0.0 {
                return None;
            }
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if f(mid) >= 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-6 {
                break;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The approximate service ceiling at M_DO, Eqs (E7)–(E10) and (57), flight level.
    ///
    /// The coefficients are derived here from Eqs (E7)–(E9), because the printed (E11)
    /// and (E12) do not follow from them (see `service_ceiling_coefficients`). T∞ at the
    /// ceiling depends on the ceiling itself; a fixed-point iteration settles it.
    pub fn service_ceiling_approx_flight_level(&self) -> f64 {
        let c = service_ceiling_coefficients(self.aircraft, self.throttle_multiplier);
        let mut fl = design_optimum(self.aircraft).point.flight_level;
        for _ in 0..50 {
            let t = self.atmosphere.temperature_k(fl);
            let inner = c.c1 * self.aircraft.record.tet_mcc_k / t + c.c2;
            if inner <= 0.0 {
                return f64::NAN;
            }
            let cl_ratio = inner.sqrt() - c.c3 * (T_TP_ISA_K / t).sqrt();
            // Eq. (57): p_DO/p_SC = 0.8 (C_L,SC/C_L,DO)(MTOM/m).
            let p = self.p_do() / (0.8 * cl_ratio * self.mtom_ratio());
            let next = flight_level_from_pressure(p);
            if (next - fl).abs() < 1e-9 {
                return next;
            }
            fl = next;
        }
        fl
    }

    /// Cabin-pressure limit: the certified maximum flight level (FL)_MO (Section 5.3).
    pub fn cabin_pressure_flight_level(&self) -> f64 {
        self.aircraft.record.fl_mo
    }

    /// Eq. (58): (p∞)_DO/(p∞)_min = 0.1412 ψ₆/(C_L)_DO exp(FL_max/208.06) (FL_max above
    /// the tropopause). Returned for reference; the exact pressure is
    /// `pressure_from_flight_level(cabin_pressure_flight_level())`.
    pub fn cabin_pressure_ratio_eq58(&self) -> f64 {
        let r = &self.aircraft.record;
        0.1412 * r.psi_6 / r.c_l_do * (r.fl_mo / 208.06).exp()
    }

    /// Maximum operating equivalent airspeed, Eq. (63), m/s.
    pub fn max_eas_m_s(&self) -> f64 {
        max_operating_eas_m_s(self.aircraft)
    }

    /// Highest static pressure (lowest flight level) allowed at a Mach number by the
    /// maximum-speed limit: (V_EAS)_MO, Eq. (60), below the crossover; M ≤ M_MO above it.
    /// `None` when the Mach number exceeds M_MO (no flight level allows it).
    pub fn max_speed_max_pressure_pa(&self, mach: f64) -> Option<f64> {
        if mach > self.aircraft.record.m_mo {
            return None;
        }
        let r = self.max_eas_m_s() / (mach * A_SL_ISA_M_S);
        Some(P_SL_ISA_PA * r * r)
    }

    /// Highest Mach number allowed at a flight level by (V_EAS)_MO (Eq. 60 solved for M)
    /// and M_MO, whichever is lower.
    pub fn max_speed_max_mach(&self, flight_level: f64) -> f64 {
        let p = pressure_from_flight_level(flight_level);
        let by_eas = self.max_eas_m_s() / A_SL_ISA_M_S * (P_SL_ISA_PA / p).sqrt();
        by_eas.min(self.aircraft.record.m_mo)
    }

    /// Highest Mach number allowed at a flight level by 250 kt CAS (Eq. 64 solved for M);
    /// only meaningful below FL100, where the limit applies.
    pub fn atc_max_mach(&self, flight_level: f64) -> f64 {
        crate::air_data::mach_from_cas(
            ATC_SPEED_LIMIT_CAS_M_S,
            pressure_from_flight_level(flight_level),
        )
    }

    /// Lowest flight level allowed at a Mach number by the maximum-speed limit.
    pub fn max_speed_min_flight_level(&self, mach: f64) -> Option<f64> {
        self.max_speed_max_pressure_pa(mach)
            .map(flight_level_from_pressure)
    }

    /// Crossover from constant EAS to constant Mach, Eq. (62).
    pub fn crossover(&self) -> EnvelopePoint {
        let m_mo = self.aircraft.record.m_mo;
        let r = self.max_eas_m_s() / (m_mo * A_SL_ISA_M_S);
        EnvelopePoint::at_pressure(m_mo, P_SL_ISA_PA * r * r)
    }

    /// Highest static pressure allowed by 250 kt CAS at a Mach number, Eq. (64), Pa.
    pub fn atc_max_pressure_pa(&self, mach: f64) -> f64 {
        let p_i = impact_pressure_from_cas_pa(ATC_SPEED_LIMIT_CAS_M_S);
        p_i / ((1.0 + 0.5 * (GAMMA - 1.0) * mach * mach).powf(GAMMA / (GAMMA - 1.0)) - 1.0)
    }

    /// Lowest flight level at which a Mach number is within 250 kt CAS (Eq. 64); the
    /// limit applies only below FL100.
    pub fn atc_min_flight_level(&self, mach: f64) -> f64 {
        flight_level_from_pressure(self.atc_max_pressure_pa(mach))
    }
}

/// x = M_AC/M_DO at the aerodynamic ceiling: the maximum of x²·(D3), found by Newton's
/// method on its derivative (Eq. 52 quotes the rounded result, 1.035).
pub fn aerodynamic_ceiling_mach_ratio() -> f64 {
    // d/dx [x² (7.373 − 23.479x + 27.713x² − 10.935x³)] / x
    let g = |x: f64| 14.746 - 70.437 * x + 110.852 * x * x - 54.675 * x * x * x;
    let dg = |x: f64| -70.437 + 221.704 * x - 164.025 * x * x;
    let mut x = 1.035;
    for _ in 0..50 {
        let step = g(x) / dg(x);
        x -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    x
}

/// Coefficients of the approximate service ceiling, Eq. (E10), derived from (E7)–(E9):
///
/// (C_T)_MCC − (Cd₀ + Cd_w) ≈ (C_T)_DO [2.5/(TR_EC(1 + 0.2M_DO²)) TET/T − 2.5] + K(C_L)_DO²,
/// so, dividing (E7) by (C_L)_DO,
/// c₁ = 2.5 (C_T)_DO / (K (C_L)_DO² TR_EC (1 + 0.2 M_DO²)),
/// c₂ = 1 − 2.5 (C_T)_DO / (K (C_L)_DO²),
/// c₃ = 0.00258 / (K (C_L)_DO M_DO)  (as printed in E13).
/// The printed (E11) lacks the (C_L)_DO² and (E12) is dimensionally inconsistent.
/// K is evaluated at the design optimum (Reynolds number of Eq. 34 there). With
/// `throttle_multiplier` ≠ 1 (footnote 12), T_R is scaled before Eq. (E3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServiceCeilingCoefficients {
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
}

pub fn service_ceiling_coefficients(
    aircraft: &Aircraft,
    throttle_multiplier: f64,
) -> ServiceCeilingCoefficients {
    let r = &aircraft.record;
    let d = design_optimum(aircraft).point;
    let t = crate::atmosphere::isa_temperature_k(d.flight_level);
    let re = reynolds_number(
        aircraft.reference_length_m,
        r.m_do,
        d.static_pressure_pa,
        speed_of_sound_m_s(t),
        dynamic_viscosity_pa_s(t),
    );
    let (_, _, _, k) = zero_lift_and_induced(aircraft, re);
    let kcl2 = k * r.c_l_do * r.c_l_do;
    let c1 =
        2.5 * throttle_multiplier * r.c_t_do / (kcl2 * r.tr_ec * (1.0 + 0.2 * r.m_do * r.m_do));
    let c2 = 1.0 - 2.5 * r.c_t_do / kcl2;
    let c3 = 0.00258 / (k * r.c_l_do * r.m_do);
    ServiceCeilingCoefficients { c1, c2, c3 }
}

/// Which operating limits a flight point violates (Section 5; footnote 12 if `relaxed`).
///
/// * manoeuvre: C_L above (C_L)_mu of Appendix D — only above FL30 (clean configuration);
/// * thrust: required thrust above the maximum continuous climb thrust, Eq. (E6);
/// * service ceiling: residual climb rate at that thrust below 300 ft/min (Eq. 54);
/// * cabin pressure: above (FL)_MO; max EAS / max Mach: Eqs (59)–(63) and M_MO;
/// * 250 kt: CAS above 250 kt below FL100 (Eq. 64).
pub fn check_state(
    aircraft: &Aircraft,
    state: &FlightState,
    point: &PointResult,
    relaxed: bool,
) -> LimitFlags {
    check_envelope(
        aircraft,
        state.mach,
        state.flight_level,
        &LimitInputs {
            lift_coefficient: point.lift_coefficient,
            drag_coefficient: point.drag_coefficient,
            thrust_coefficient: point.thrust_coefficient,
            flight_idle: point.flight_idle,
            air_temperature_k: point.air_temperature_k,
            true_airspeed_m_s: point.true_airspeed_m_s,
            static_pressure_pa: point.static_pressure_pa,
        },
        relaxed,
    )
}

/// What [`check_envelope`] reads of a point's `PointResult` (the fields of the same
/// names), for a caller that holds them elsewhere (the whole-flight integration's
/// lanes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitInputs {
    pub lift_coefficient: f64,
    pub drag_coefficient: f64,
    pub thrust_coefficient: f64,
    pub flight_idle: bool,
    pub air_temperature_k: f64,
    pub true_airspeed_m_s: f64,
    pub static_pressure_pa: f64,
}

/// [`check_state`] of a point at `mach` and `flight_level` whose results are `point`.
pub fn check_envelope(
    aircraft: &Aircraft,
    mach: f64,
    fl: f64,
    point: &LimitInputs,
    relaxed: bool,
) -> LimitFlags {
    let r = &aircraft.record;
    let mut flags = LimitFlags::empty();
    let (lift_ratio, throttle) = if relaxed {
        (
            LOW_SPEED_MAX_LIFT_RATIO * RELAXATION_FACTOR,
            RELAXATION_FACTOR,
        )
    } else {
        (LOW_SPEED_MAX_LIFT_RATIO, 1.0)
    };
    if fl > CLEAN_CONFIGURATION_MIN_FL
        && point.lift_coefficient > r.c_l_do * max_usable_lift_ratio(aircraft, mach, lift_ratio)
    {
        flags.insert(LimitFlags::MANOEUVRE);
    }
    let c_t_max = max_climb_thrust_coefficient(aircraft, point.air_temperature_k, mach, throttle);
    if !point.flight_idle && point.thrust_coefficient > c_t_max {
        flags.insert(LimitFlags::THRUST);
    }
    let residual =
        point.true_airspeed_m_s * (c_t_max - point.drag_coefficient) / point.lift_coefficient;
    if residual < SERVICE_CEILING_CLIMB_RATE_M_S {
        flags.insert(LimitFlags::SERVICE_CEILING);
    }
    if fl > r.fl_mo {
        flags.insert(LimitFlags::CABIN_PRESSURE);
    }
    let p = point.static_pressure_pa;
    if eas_from_mach_m_s(mach, p) > max_operating_eas_m_s(aircraft) {
        flags.insert(LimitFlags::MAX_EAS);
    }
    if mach > r.m_mo {
        flags.insert(LimitFlags::MAX_MACH);
    }
    if fl < ATC_SPEED_LIMIT_BELOW_FL && cas_from_mach_m_s(mach, p) > ATC_SPEED_LIMIT_CAS_M_S {
        flags.insert(LimitFlags::ATC_250_KT);
    }
    flags
}

/// [`check_envelope`] of N points at once, lane `k` the flags of `check_envelope(
/// aircraft, mach[k], fl[k], lane k of point, relaxed)`: the same operations in the
/// same order, written without branches (every test computed, the results masked)
/// so that the lane loop compiles to vector instructions; only the 250-kt test of a
/// lane within `ATC_TEST_MARGIN` of the limit, whose calibrated airspeed needs two
/// powers, runs for that lane alone. For the
/// whole-flight integration's end points (`PointLanes`).
#[inline(always)]
pub fn check_envelope_lanes<const N: usize>(
    aircraft: &Aircraft,
    mach: &[f64; N],
    fl: &[f64; N],
    point: &PointLanes<N>,
    relaxed: bool,
) -> [LimitFlags; N] {
    let r = &aircraft.record;
    let (lift_ratio, throttle) = if relaxed {
        (
            LOW_SPEED_MAX_LIFT_RATIO * RELAXATION_FACTOR,
            RELAXATION_FACTOR,
        )
    } else {
        (LOW_SPEED_MAX_LIFT_RATIO, 1.0)
    };
    let max_eas = max_operating_eas_m_s(aircraft);
    let flag = |on: bool, f: LimitFlags| f.bits() & (on as u32).wrapping_neg();
    let mut bits = [0u32; N];
    let mut any_low = false;
    for k in 0..N {
        let (m, f) = (mach[k], fl[k]);
        let c_l = point.lift_coefficient[k];
        let manoeuvre = (f > CLEAN_CONFIGURATION_MIN_FL)
            & (c_l > r.c_l_do * max_usable_lift_ratio(aircraft, m, lift_ratio));
        let c_t_max =
            max_climb_thrust_coefficient(aircraft, point.air_temperature_k[k], m, throttle);
        let thrust = !point.flight_idle[k] & (point.thrust_coefficient[k] > c_t_max);
        let residual = point.true_airspeed_m_s[k] * (c_t_max - point.drag_coefficient[k]) / c_l;
        let p = point.static_pressure_pa[k];
        bits[k] = flag(manoeuvre, LimitFlags::MANOEUVRE)
            | flag(thrust, LimitFlags::THRUST)
            | flag(
                residual < SERVICE_CEILING_CLIMB_RATE_M_S,
                LimitFlags::SERVICE_CEILING,
            )
            | flag(f > r.fl_mo, LimitFlags::CABIN_PRESSURE)
            | flag(eas_from_mach_m_s(m, p) > max_eas, LimitFlags::MAX_EAS)
            | flag(m > r.m_mo, LimitFlags::MAX_MACH);
        any_low |= f < ATC_SPEED_LIMIT_BELOW_FL;
    }
    if any_low {
        // CAS above 250 kt is the impact pressure above that of 250 kt (Eq. B5 is
        // monotone). With p_i from (1 + 0.2 M²)³ √(1 + 0.2 M²) (Eq. B1 without the
        // power, a few ulps from it) the lanes farther from the limit than
        // `ATC_TEST_MARGIN` are decided in the vector loop, as the exact test decides
        // them; those nearer (few) take the exact test.
        let limit_pa = impact_pressure_from_cas_pa(ATC_SPEED_LIMIT_CAS_M_S);
        let (over_pa, under_pa) = (
            limit_pa * (1.0 + ATC_TEST_MARGIN),
            limit_pa * (1.0 - ATC_TEST_MARGIN),
        );
        let mut near = [false; N];
        let mut any_near = false;
        for k in 0..N {
            let low = fl[k] < ATC_SPEED_LIMIT_BELOW_FL;
            let x = total_temperature_ratio(mach[k]);
            let p_i = point.static_pressure_pa[k] * (x * x * x * x.sqrt() - 1.0);
            let (over, under) = (p_i > over_pa, p_i < under_pa);
            bits[k] |= flag(low & over, LimitFlags::ATC_250_KT);
            near[k] = low & !over & !under;
            any_near |= near[k];
        }
        if any_near {
            for k in 0..N {
                if near[k]
                    && cas_from_mach_m_s(mach[k], point.static_pressure_pa[k])
                        > ATC_SPEED_LIMIT_CAS_M_S
                {
                    bits[k] |= LimitFlags::ATC_250_KT.bits();
                }
            }
        }
    }
    bits.map(LimitFlags)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;
    use crate::performance::{evaluate, ModelOptions};

    fn a320() -> &'static Aircraft {
        AircraftDatabase::embedded().get("A320").unwrap()
    }

    #[test]
    fn envelope_in_lanes_is_check_state_lane_by_lane() {
        // Random states from the ground to above FL_MO, from slow to beyond M_MO, light
        // to heavy, climbing and descending, eight at a time, strict and relaxed: the
        // lanes' flags are `check_state`'s, and every flag occurs.
        let a = a320();
        let o = ModelOptions::default();
        let mut uniform = crate::test_rng::uniform(0x9e37_79b9_7f4a_7c15u64);
        let mut seen = 0u32;
        let mut compared = 0;
        for run in 0..400 {
            let relaxed = run % 2 == 0;
            let mut lanes = PointLanes::<8>::zeroed();
            let (mut mach, mut fl) = ([0.0; 8], [0.0; 8]);
            let mut expected = [LimitFlags::empty(); 8];
            let mut k = 0;
            while k < 8 {
                let mut s = FlightState::steady(
                    a.mtom_kg * (0.45 + 0.6 * uniform()),
                    0.2 + 0.75 * uniform(),
                    450.0 * uniform(),
                );
                s.rate_of_climb_m_s = -20.0 + 40.0 * uniform();
                let Ok(p) = evaluate(a, &s, &o) else {
                    continue;
                };
                lanes.lift_coefficient[k] = p.lift_coefficient;
                lanes.drag_coefficient[k] = p.drag_coefficient;
                lanes.thrust_coefficient[k] = p.thrust_coefficient;
                lanes.flight_idle[k] = p.flight_idle;
                lanes.air_temperature_k[k] = p.air_temperature_k;
                lanes.true_airspeed_m_s[k] = p.true_airspeed_m_s;
                lanes.static_pressure_pa[k] = p.static_pressure_pa;
                (mach[k], fl[k]) = (s.mach, s.flight_level);
                expected[k] = check_state(a, &s, &p, relaxed);
                k += 1;
            }
            let got = check_envelope_lanes(a, &mach, &fl, &lanes, relaxed);
            assert_eq!(got, expected, "run {run}");
            for f in expected {
                seen |= f.bits();
            }
            compared += 8;
        }
        assert_eq!(seen, (1 << 7) - 1, "{seen:b}");
        assert_eq!(compared, 3200);
    }

    #[test]
    fn lanes_250_kt_test_is_the_exact_test_at_the_limit() {
        // Mach numbers at 250 kt CAS times 1 ± δ, δ from 0 (the exact test's rounding
        // decides) through the margin to far from it, at pressures from FL0 to FL100:
        // the lanes' ATC flag is the exact test's (CAS from Eqs B1, B6 against 250 kt),
        // and it is set on both sides where the exact test sets it.
        let a = a320();
        let deltas = [0.0, 1e-15, 1e-13, 1e-11, 1e-9, 2e-9, 1e-7, 1e-3, 0.2];
        let (mut set, mut clear) = (0, 0);
        for step in 0..40 {
            let p = 69_700.0 + 800.0 * step as f64;
            let mut lanes = PointLanes::<8>::zeroed();
            lanes.static_pressure_pa = [p; 8];
            for sign in [-1.0, 1.0] {
                for chunk in deltas.chunks(8).chain([&deltas[1..]]) {
                    let mut mach = [0.5; 8];
                    for (m, d) in mach.iter_mut().zip(chunk) {
                        let cas = ATC_SPEED_LIMIT_CAS_M_S * (1.0 + sign * d);
                        *m = crate::air_data::mach_from_cas(cas, p);
                    }
                    let fl = [50.0; 8];
                    let got = check_envelope_lanes(a, &mach, &fl, &lanes, false);
                    for k in 0..8 {
                        let exact = cas_from_mach_m_s(mach[k], p) > ATC_SPEED_LIMIT_CAS_M_S;
                        assert_eq!(
                            got[k].contains(LimitFlags::ATC_250_KT),
                            exact,
                            "p {p} M {}",
                            mach[k]
                        );
                        if exact {
                            set += 1;
                        } else {
                            clear += 1;
                        }
                    }
                }
            }
        }
        assert!(set > 300 && clear > 300, "{set} {clear}");
    }

    #[test]
    fn aerodynamic_ceiling_relations_follow_from_appendix_d() {
        // Eq. (52): M_AC ≈ 1.035 M_DO; Eq. (53): p_DO/p_AC ≈ 0.544·1.8·MTOM/m ≈ 0.98 MTOM/m.
        let x = aerodynamic_ceiling_mach_ratio();
        assert!((x - 1.035).abs() < 0.002, "{x}");
        let shape = 7.373 - 23.479 * x + 27.713 * x * x - 10.935 * x * x * x;
        assert!(
            (0.8 * x * x * shape - 0.544).abs() < 0.001,
            "{}",
            0.8 * x * x * shape
        );
        assert!((0.544f64 * 1.8 - 0.98).abs() < 0.001);
        let e = Envelope::new(a320(), 0.9 * a320().mtom_kg, Atmosphere::ISA).unwrap();
        let exact = e.aerodynamic_ceiling();
        let approx = e.aerodynamic_ceiling_approx();
        assert!((exact.flight_level - approx.flight_level).abs() < 0.5);
        // D1 and D3 meet at M/M_DO = 0.7 (to the printed digits).
        let m = 0.7 * a320().record.m_do;
        let below = 1.8 * (1.0 + 0.089 * 0.7 - 0.603 * 0.49);
        assert!((max_usable_lift_ratio(a320(), m, 1.8) - below).abs() < 1e-3);
    }

    #[test]
    fn manoeuvre_boundary_passes_through_lift_limit() {
        // On the boundary the lift coefficient equals (C_L)_mu exactly (Eq. 47 ⇔ Eq. 16).
        let m = 0.9 * a320().mtom_kg;
        let e = Envelope::new(a320(), m, Atmosphere::ISA).unwrap();
        let mach = 0.7;
        let p = e.manoeuvre_min_pressure_pa(mach);
        let c_l = m * G_ISA_M_S2 / (0.7 * p * mach * mach * 122.4);
        let c_l_mu = a320().record.c_l_do * max_usable_lift_ratio(a320(), mach, 1.8);
        assert!((c_l / c_l_mu - 1.0).abs() < 1e-12);
    }

    #[test]
    fn service_ceiling_exact_and_approximate_agree() {
        let ac = a320();
        for (frac, dev) in [(0.9, 0.0), (0.7, 0.0), (0.9, 20.0)] {
            let e =
                Envelope::new(ac, frac * ac.mtom_kg, Atmosphere::with_isa_deviation(dev)).unwrap();
            let exact = e.service_ceiling_flight_level(ac.record.m_do).unwrap();
            let approx = e.service_ceiling_approx_flight_level();
            // The approximation drops the (1−0.53(M−M_EC)²) factor and the polar's
            // dependence on C_L; measured agreement is better than 10 FL.
            assert!(
                (exact - approx).abs() < 10.0,
                "{frac} {dev}: {exact} vs {approx}"
            );
            // At the exact ceiling the residual climb rate is 300 ft/min.
            let r = e.residual_climb_rate_m_s(ac.record.m_do, exact);
            assert!((r - SERVICE_CEILING_CLIMB_RATE_M_S).abs() < 1e-6);
        }
        // Heavier and warmer both lower the ceiling (Section 5.2).
        let heavy = Envelope::new(ac, 0.9 * ac.mtom_kg, Atmosphere::ISA).unwrap();
        let light = Envelope::new(ac, 0.7 * ac.mtom_kg, Atmosphere::ISA).unwrap();
        let warm =
            Envelope::new(ac, 0.9 * ac.mtom_kg, Atmosphere::with_isa_deviation(20.0)).unwrap();
        let m = ac.record.m_do;
        assert!(heavy.service_ceiling_flight_level(m) < light.service_ceiling_flight_level(m));
        assert!(warm.service_ceiling_flight_level(m) < heavy.service_ceiling_flight_level(m));
    }

    #[test]
    fn cabin_and_speed_limits() {
        let ac = a320();
        let e = Envelope::new(ac, 60_000.0, Atmosphere::ISA).unwrap();
        // Eq. (58) against the exact pressure at FL410.
        let exact = design_optimum(ac).point.static_pressure_pa / pressure_from_flight_level(410.0);
        assert!((e.cabin_pressure_ratio_eq58() / exact - 1.0).abs() < 1e-3);
        // Eq. (63): V_EAS,MO = 0.57 (0.82 + 0.1) a_SL = 178.4 m/s (347 kt).
        assert!((e.max_eas_m_s() - 178.45).abs() < 0.05);
        // Crossover (Eq. 62): at M_MO the EAS limit is met.
        let co = e.crossover();
        let eas = eas_from_mach_m_s(co.mach, co.static_pressure_pa);
        assert!((eas - e.max_eas_m_s()).abs() < 1e-9);
        assert!(e.max_speed_min_flight_level(0.83).is_none());
        // Eq. (60) solved for M and Eq. (64) solved for M agree with the forward forms.
        let m = e.max_speed_max_mach(150.0);
        assert!((e.max_speed_min_flight_level(m).unwrap() - 150.0).abs() < 1e-9);
        assert!((e.atc_min_flight_level(e.atc_max_mach(50.0)) - 50.0).abs() < 1e-6);
        assert_eq!(e.max_speed_max_mach(350.0), 0.82);
        // Eq. (64): at its minimum flight level, M has exactly 250 kt CAS.
        let fl = e.atc_min_flight_level(0.4);
        let cas = cas_from_mach_m_s(0.4, pressure_from_flight_level(fl));
        assert!((cas - ATC_SPEED_LIMIT_CAS_M_S).abs() < 1e-6);
    }

    #[test]
    fn check_state_flags_what_is_violated() {
        let ac = a320();
        let opts = ModelOptions::default();
        let cruise = FlightState::steady(65_000.0, 0.78, 350.0);
        let p = evaluate(ac, &cruise, &opts).unwrap();
        assert!(check_state(ac, &cruise, &p, false).is_empty());
        // Too slow and too high: over the buffet boundary and above FL_MO.
        let high = FlightState::steady(70_000.0, 0.6, 420.0);
        let p = evaluate(ac, &high, &opts).unwrap();
        let high_flags = check_state(ac, &high, &p, false);
        assert!(
            high_flags.contains(LimitFlags::MANOEUVRE)
                && high_flags.contains(LimitFlags::CABIN_PRESSURE),
            "{high_flags}"
        );
        // Fast and low: over 250 kt below FL100, over V_EAS,MO.
        let low = FlightState::steady(60_000.0, 0.62, 50.0);
        let p = evaluate(ac, &low, &opts).unwrap();
        let f = check_state(ac, &low, &p, false);
        assert!(
            f.contains(LimitFlags::ATC_250_KT) && f.contains(LimitFlags::MAX_EAS),
            "{f}"
        );
        // Relaxation only ever removes flags.
        let relaxed = check_state(ac, &high, &evaluate(ac, &high, &opts).unwrap(), true);
        assert_eq!(relaxed.bits() & !high_flags.bits(), 0);
    }
}
