//! The point model's equations (Sections 2, 6 and 7): climb gradient (Eq. 4), lift
//! and lift coefficient (Eqs 8–9, 16), required thrust with the mass-loss term solved
//! self-consistently (Eq. 13), thrust coefficient (17–18), engine efficiency (24),
//! fuel flow (19), deterioration (66) and the flight-idle floor (65).
//!
//! One implementation, [`evaluate_points`], for N points at a time: [`evaluate`] runs
//! it for one point, the batch paths (`batch`) for [`LANES`](crate::lanes::LANES). It
//! takes only points that passed `point::check_point`, so it cannot fail. This is the
//! hot path: it allocates nothing.

use crate::aerodynamics::{reynolds_number, wave_drag, zero_lift_and_induced};
use crate::aircraft::Aircraft;
use crate::atmosphere::{density_kg_m3, dynamic_viscosity_pa_s, pressure_from_flight_level};
use crate::constants::GAMMA;
use crate::engine::{
    appendix_c_coefficients, eq24_efficiency_with_slope, normalised_efficiency_with_slope_from,
    EngineAtMach, EQ24_MAX_NORMALISED_THRUST, EQ24_MIN_NORMALISED_THRUST, MIN_ENGINE_MACH,
};
use crate::error::ModelError;
use crate::flags::ModelFlags;
use crate::flight_idle::flight_idle_fuel_flow_kg_s;
use crate::lanes::{PointLanes, PreparedLanes, PreparedTerms, StateLanes};
use crate::point::check_mass;
pub use crate::point::{
    check_point, validate_state, AirTemperature, CheckedPoint, FlightState, GroundTrack,
    ModelOptions, PointResult,
};

/// Lowest flight level of the clean configuration (Section 5.1, Appendix D: FL 30).
pub const CLEAN_CONFIGURATION_MIN_FL: f64 = 30.0;
/// Low-speed maximum usable lift ratio (C_L)_mu/(C_L)_DO, Eq. (D5).
pub const LOW_SPEED_MAX_LIFT_RATIO: f64 = 1.8;

/// Evaluates one flight point (Section 6 scheme, Section 7 flight idle) after checking
/// the options and the state.
pub fn evaluate(
    aircraft: &Aircraft,
    state: &FlightState,
    options: &ModelOptions,
) -> Result<PointResult, ModelError> {
    options.validate()?;
    let point = check_point(aircraft, state, options)?;
    Ok(evaluate_checked(aircraft, &point, options))
}

/// Evaluates one point that passed `check_point` with these `options` (already
/// validated): for callers that check once and evaluate a point several times (at
/// several masses, `CheckedPoint::with_mass`).
#[inline]
pub fn evaluate_checked(
    aircraft: &Aircraft,
    point: &CheckedPoint,
    options: &ModelOptions,
) -> PointResult {
    let mut lanes = StateLanes::<1>::zeroed();
    lanes.set(0, point);
    let mut out = PointLanes::<1>::zeroed();
    evaluate_points(aircraft, options, &lanes, &mut out);
    out.result(0)
}

/// The fuel flow of [`evaluate_checked`], bit for bit, computing only what it needs:
/// for callers that want nothing else (the whole-flight integration evaluates it at
/// every RK4 stage). The same equations in the same order, so the same bits; the
/// quantities that only feed other outputs (density, L/D, Oswald factor, the η_o of
/// Eq. 1, the flags) are left out ([`evaluate_fuel_flow_points`]).
#[inline]
pub fn fuel_flow_checked(aircraft: &Aircraft, point: &CheckedPoint, options: &ModelOptions) -> f64 {
    let mut lanes = StateLanes::<1>::zeroed();
    lanes.set(0, point);
    let mut out = PointLanes::<1>::zeroed();
    evaluate_fuel_flow_points(aircraft, options, &lanes, &mut out);
    out.fuel_flow_kg_s[0]
}

impl<const N: usize> PreparedLanes<N> {
    /// [`prepare_points`] of N checked states (checked with these `options`).
    #[inline(always)]
    pub fn new(aircraft: &Aircraft, options: &ModelOptions, s: &StateLanes<N>) -> Self {
        let mut outputs = PointLanes::zeroed();
        let terms = prepare_points(aircraft, options, s, &mut outputs);
        PreparedLanes { outputs, terms }
    }

    /// [`Self::new`] in place: the outputs that do not depend on the mass and the
    /// terms of `s` written over the last ones (the outputs that depend on the mass
    /// are not written: zero if they were), for a caller that prepares many states
    /// into one buffer (the whole-flight integration).
    #[inline(always)]
    pub fn prepare(&mut self, aircraft: &Aircraft, options: &ModelOptions, s: &StateLanes<N>) {
        prepare_lanes::<N, true>(aircraft, options, s, &mut self.terms, &mut self.outputs);
    }

    /// [`finish_points`] at `mass_kg` into `out` (every lane written): the bits of
    /// [`evaluate_points`] of the states at those masses. Same `aircraft` and `options`
    /// as [`Self::new`]; the masses must pass `CheckedPoint::with_mass`'s checks.
    #[inline(always)]
    pub fn finish(
        &self,
        aircraft: &Aircraft,
        options: &ModelOptions,
        mass_kg: &[f64; N],
        out: &mut PointLanes<N>,
    ) {
        *out = self.outputs;
        finish_points(aircraft, options, &self.terms, mass_kg, out);
    }

    /// [`Self::finish`]'s `fuel_flow_kg_s`, `thrust_n`, `map_overall_efficiency` and
    /// `flight_idle` alone, the same bits, into those fields of `out` (the others
    /// are not written): for the whole-flight integration's predictor passes, which
    /// read nothing else. `out` must hold the mass-independent outputs the kernel
    /// reads (g_n, sin θ, M, Cd₀, K, the engine's normalising values, flight idle) of
    /// this preparation: with `fresh` they are copied from [`Self::outputs`] first
    /// (those alone), else they are there from an earlier call. Each lane's mass-loss
    /// iteration starts from `start_fuel_flow_kg_s` (a guess: the bits then differ
    /// from [`Self::finish`]'s at rounding level, within its tolerance).
    #[inline(always)]
    pub fn finish_thrust(
        &self,
        aircraft: &Aircraft,
        options: &ModelOptions,
        mass_kg: &[f64; N],
        out: &mut PointLanes<N>,
        fresh: bool,
        start_fuel_flow_kg_s: &[f64; N],
    ) {
        if fresh {
            let given = &self.outputs;
            out.gravity_m_s2 = given.gravity_m_s2;
            out.sin_climb_angle = given.sin_climb_angle;
            out.mach = given.mach;
            out.zero_lift_drag_coefficient = given.zero_lift_drag_coefficient;
            out.lift_dependent_drag_factor = given.lift_dependent_drag_factor;
            out.best_efficiency = given.best_efficiency;
            out.thrust_coefficient_at_best_efficiency = given.thrust_coefficient_at_best_efficiency;
            out.flight_idle_fuel_flow_kg_s = given.flight_idle_fuel_flow_kg_s;
        }
        finish_lanes::<N, false, true>(
            aircraft,
            options,
            &self.terms,
            mass_kg,
            start_fuel_flow_kg_s,
            out,
        );
    }

    /// The fuel flow of lane `k` at `mass_kg`: the bits of [`Self::finish`]'s
    /// `fuel_flow_kg_s[k]`, computing only what the fuel flow needs (the whole-flight
    /// integration's RK4 stages want nothing else). The mass must pass
    /// `CheckedPoint::with_mass`'s checks.
    #[inline(always)]
    pub fn lane_fuel_flow_kg_s(
        &self,
        aircraft: &Aircraft,
        options: &ModelOptions,
        k: usize,
        mass_kg: f64,
    ) -> f64 {
        let lane = self.lane(k);
        let mut out = lane.outputs;
        finish_lanes::<1, false, false>(
            aircraft,
            options,
            &lane.terms,
            &[mass_kg],
            &[0.0],
            &mut out,
        );
        out.fuel_flow_kg_s[0]
    }
}

/// One checked state prepared for evaluation at several masses (the whole-flight
/// integration needs up to four per state): its mass-independent part
/// ([`prepare_points`]) computed once, each evaluation only [`finish_points`]. Every
/// method takes the `aircraft` and `options` it was prepared with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedPoint {
    point: CheckedPoint,
    lanes: PreparedLanes<1>,
}

impl PreparedPoint {
    /// Prepares a point that passed `check_point` with these `options`.
    #[inline]
    pub fn new(aircraft: &Aircraft, point: &CheckedPoint, options: &ModelOptions) -> Self {
        let mut state = StateLanes::<1>::zeroed();
        state.set(0, point);
        PreparedPoint {
            point: *point,
            lanes: PreparedLanes::new(aircraft, options, &state),
        }
    }

    /// The checked point it was prepared from.
    #[inline]
    pub fn point(&self) -> &CheckedPoint {
        &self.point
    }

    /// All lanes of the point at `mass_kg` (checked by the caller).
    #[inline(always)]
    fn finish(&self, aircraft: &Aircraft, options: &ModelOptions, mass_kg: f64) -> PointLanes<1> {
        let mut out = self.lanes.outputs;
        finish_points(aircraft, options, &self.lanes.terms, &[mass_kg], &mut out);
        out
    }

    /// The fuel flow of the point at `mass_kg` (checked by the caller), computing only
    /// what it needs (`finish_lanes` without the other outputs).
    #[inline(always)]
    fn finish_fuel_flow(&self, aircraft: &Aircraft, options: &ModelOptions, mass_kg: f64) -> f64 {
        let mut out = self.lanes.outputs;
        finish_lanes::<1, false, false>(
            aircraft,
            options,
            &self.lanes.terms,
            &[mass_kg],
            &[0.0],
            &mut out,
        );
        out.fuel_flow_kg_s[0]
    }

    /// `evaluate_checked` of the point at its own mass, bit for bit.
    #[inline]
    pub fn evaluate(&self, aircraft: &Aircraft, options: &ModelOptions) -> PointResult {
        self.finish(aircraft, options, self.point.state().mass_kg)
            .result(0)
    }

    /// `fuel_flow_checked` of the point at its own mass, bit for bit.
    #[inline]
    pub fn fuel_flow_kg_s(&self, aircraft: &Aircraft, options: &ModelOptions) -> f64 {
        self.finish_fuel_flow(aircraft, options, self.point.state().mass_kg)
    }

    /// `evaluate_checked` of `point().with_mass(mass_kg)`, bit for bit, with the same
    /// error for a mass out of range.
    #[inline]
    pub fn evaluate_at(
        &self,
        aircraft: &Aircraft,
        options: &ModelOptions,
        mass_kg: f64,
    ) -> Result<PointResult, ModelError> {
        check_mass(aircraft, mass_kg)?;
        Ok(self.finish(aircraft, options, mass_kg).result(0))
    }

    /// The point at `mass_kg`, checked as `CheckedPoint::with_mass` does (the
    /// preparation holds at every mass).
    #[inline]
    pub fn with_mass(&self, aircraft: &Aircraft, mass_kg: f64) -> Result<Self, ModelError> {
        Ok(PreparedPoint {
            point: self.point.with_mass(aircraft, mass_kg)?,
            lanes: self.lanes,
        })
    }

    /// `fuel_flow_checked` of `point().with_mass(mass_kg)`, bit for bit, with the same
    /// error for a mass out of range.
    #[inline]
    pub fn fuel_flow_at(
        &self,
        aircraft: &Aircraft,
        options: &ModelOptions,
        mass_kg: f64,
    ) -> Result<f64, ModelError> {
        check_mass(aircraft, mass_kg)?;
        Ok(self.finish_fuel_flow(aircraft, options, mass_kg))
    }
}

/// Convergence test of the mass-loss iteration (relative change of ṁ_f): far below the
/// model's own accuracy (a few per cent), reached in a few Newton steps
/// (`benches/README.md`).
pub const MASS_LOSS_TOLERANCE: f64 = 1e-10;
/// Iterations after which a point is flagged `MASS_LOSS_NOT_CONVERGED`.
pub const MASS_LOSS_MAX_ITERATIONS: u32 = 20;

/// `bit` when `condition`, else 0 (a select, not a branch).
#[inline(always)]
fn flag_if(condition: bool, bit: ModelFlags) -> u32 {
    if condition {
        bit.bits()
    } else {
        0
    }
}

/// A lane's yes/no held as 64 bits, all ones or all zeros: the width of the f64 lanes
/// and of their comparisons, so that the vectoriser keeps it in a register (a `bool`
/// lane is a byte, packed and unpacked at every use).
#[inline(always)]
fn lane_mask(condition: bool) -> u64 {
    u64::from(condition).wrapping_neg()
}

/// Evaluates N checked points (Section 6 scheme, Section 7 flight idle; `options`
/// checked too). Every lane of `out` is written: [`prepare_points`], then
/// [`finish_points`] at the states' own masses.
#[inline(always)]
pub fn evaluate_points<const N: usize>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    s: &StateLanes<N>,
    out: &mut PointLanes<N>,
) {
    evaluate_lanes::<N, true>(aircraft, options, s, &mut PreparedTerms::zeroed(), out);
}

/// [`evaluate_points`] for a caller that wants only the fuel flow: `out.fuel_flow_kg_s`
/// gets the same bits, the outputs that only feed other outputs (density, Oswald
/// factor, L/D, C_T, the η_o of Eq. 1, the flags, ...) are not computed and the other
/// fields of `out` hold no meaningful values.
#[inline(always)]
pub fn evaluate_fuel_flow_points<const N: usize>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    s: &StateLanes<N>,
    out: &mut PointLanes<N>,
) {
    evaluate_lanes::<N, false>(aircraft, options, s, &mut PreparedTerms::zeroed(), out);
}

/// [`evaluate_points`] (`ALL`) or [`evaluate_fuel_flow_points`] with the room for the
/// prepared terms given: a batch keeps one for all its chunks, which spares filling it
/// with zeros per chunk (every lane is written).
#[inline(always)]
pub(crate) fn evaluate_lanes<const N: usize, const ALL: bool>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    s: &StateLanes<N>,
    terms: &mut PreparedTerms<N>,
    out: &mut PointLanes<N>,
) {
    prepare_lanes::<N, ALL>(aircraft, options, s, terms, out);
    finish_lanes::<N, ALL, false>(aircraft, options, terms, &s.mass_kg, &[0.0; N], out);
}

/// The part of [`evaluate_points`] that does not depend on the mass: writes the outputs
/// that do not depend on it into `out` (those of [`PreparedLanes::outputs`]) and
/// returns the terms [`finish_points`] needs besides them and the masses. Only the
/// masses of `s` are not read.
///
/// Each stage of the kernel is a loop over the lanes with no branches (the equations'
/// cases become selects) and no library calls (`math::exp`/`math::ln`), so the
/// compiler turns it into SIMD code; the points are independent, so the Newton
/// iteration of one hides the division latency of another.
#[inline(always)]
pub fn prepare_points<const N: usize>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    s: &StateLanes<N>,
    out: &mut PointLanes<N>,
) -> PreparedTerms<N> {
    let mut terms = PreparedTerms::<N>::zeroed();
    prepare_lanes::<N, true>(aircraft, options, s, &mut terms, out);
    terms
}

/// [`prepare_points`] into `terms` (every lane written); with `ALL` false only the
/// outputs [`finish_lanes`] reads are written (those the fuel flow depends on).
#[inline(always)]
fn prepare_lanes<const N: usize, const ALL: bool>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    s: &StateLanes<N>,
    terms: &mut PreparedTerms<N>,
    out: &mut PointLanes<N>,
) {
    let r = &aircraft.record;
    let per_watt = 1.0 / (options.deterioration_factor * options.lower_calorific_value_j_kg);
    for k in 0..N {
        // Air: pressure from the flight level by definition; temperature, speed of
        // sound and true airspeed as the checks resolved them.
        let fl = s.flight_level[k];
        let p = pressure_from_flight_level(fl);
        let t = s.air_temperature_k[k];
        let a = s.speed_of_sound_m_s[k];
        let mu = dynamic_viscosity_pa_s(t);
        let mach = s.mach[k];
        let v = s.true_airspeed_m_s[k];

        // Eq. (4): climb gradient (|sin θ| < ½ checked by `check_point`, which
        // computed it).
        let sin_theta = s.sin_climb_angle[k];
        let cos_theta = (1.0 - sin_theta * sin_theta).sqrt();

        // Eq. (16) with 1/(q S) computed once: C_L, C_T and τ all divide by it. Eq. (34)
        // Reynolds number, Eqs (32)–(38) the terms of the polar that do not depend on
        // C_L.
        let q_s = 0.5 * GAMMA * p * mach * mach * r.wing_area_m2;
        let per_q_s = 1.0 / q_s;
        let re = reynolds_number(aircraft.reference_length_m, mach, p, a, mu);
        let (c_f, cd_0, e_ls, k_induced) = zero_lift_and_induced(aircraft, re);

        // B of Eq. (13), and the divisions by quantities fixed for the point, done
        // once, off the iteration's critical path.
        let b_term = v + cos_theta * s.tailwind_m_s[k];
        let engine = EngineAtMach::new(aircraft, mach);
        let flow_per_watt = v * per_watt;
        let [h1, h2, h3] = appendix_c_coefficients(engine.sigma);
        terms.cos_climb_angle[k] = cos_theta;
        terms.per_q_s[k] = per_q_s;
        terms.b_term[k] = b_term;
        terms.flow_per_watt[k] = flow_per_watt;
        terms.b_flow_per_watt[k] = b_term * flow_per_watt;
        terms.tau_per_newton[k] = per_q_s / engine.thrust_coefficient_at_best_efficiency;
        terms.sigma[k] = engine.sigma;
        terms.appendix_c_h1[k] = h1;
        terms.appendix_c_h2[k] = h2;
        terms.appendix_c_h3[k] = h3;
        terms.true_airspeed_rate_m_s2[k] = s.true_airspeed_rate_m_s2[k];
        terms.tailwind_rate_m_s2[k] = s.tailwind_rate_m_s2[k];
        terms.rate_of_climb_m_s[k] = s.rate_of_climb_m_s[k];

        // What `finish_lanes` reads.
        out.mach[k] = mach;
        out.true_airspeed_m_s[k] = v;
        out.gravity_m_s2[k] = s.gravity_m_s2[k];
        out.sin_climb_angle[k] = sin_theta;
        out.zero_lift_drag_coefficient[k] = cd_0;
        out.lift_dependent_drag_factor[k] = k_induced;
        out.best_efficiency[k] = engine.best_efficiency;
        out.thrust_coefficient_at_best_efficiency[k] = engine.thrust_coefficient_at_best_efficiency;
        out.flight_idle_fuel_flow_kg_s[k] = flight_idle_fuel_flow_kg_s(aircraft, fl);
        if ALL {
            out.static_pressure_pa[k] = p;
            out.air_temperature_k[k] = t;
            out.density_kg_m3[k] = density_kg_m3(p, t);
            out.speed_of_sound_m_s[k] = a;
            out.dynamic_viscosity_pa_s[k] = mu;
            out.reynolds_number[k] = re;
            out.skin_friction_coefficient[k] = c_f;
            out.oswald_factor[k] = e_ls;
            out.flags[k] = flag_if(
                fl < CLEAN_CONFIGURATION_MIN_FL,
                ModelFlags::BELOW_CLEAN_ALTITUDE,
            ) | flag_if(mach < MIN_ENGINE_MACH, ModelFlags::MACH_BELOW_RANGE)
                | flag_if(mach > r.m_mo, ModelFlags::MACH_ABOVE_MMO);
        }
    }
}

/// The part of [`evaluate_points`] that depends on the mass: the lift coefficient
/// (Eqs 9, 16), the polar's C_L terms (Eqs 39–45), Eq. (13) and its mass-loss term,
/// Eqs (17)–(24), (19), (66), the flight-idle selection (Section 7) and the flags, at
/// `mass_kg`, from `terms` and the outputs of [`prepare_points`] in `out` (the rest of
/// `out` is written). The same operations in the same order as at the states' own
/// masses, so the same bits as [`evaluate_points`] of the states at `mass_kg`; the
/// masses must have passed the checks of `CheckedPoint::with_mass`.
#[inline(always)]
pub fn finish_points<const N: usize>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    terms: &PreparedTerms<N>,
    mass_kg: &[f64; N],
    out: &mut PointLanes<N>,
) {
    finish_lanes::<N, true, false>(aircraft, options, terms, mass_kg, &[0.0; N], out)
}

/// [`finish_points`]; with `ALL` false only `out.fuel_flow_kg_s` is written (from
/// the outputs `prepare_lanes::<N, false>` wrote), and with `PASS` also `thrust_n`,
/// `map_overall_efficiency` and `flight_idle` (`PreparedLanes::finish_thrust`).
/// Each lane's mass-loss iteration starts from `start_fuel_flow_kg_s` (zeros: the
/// bits of [`finish_points`] and of the point model).
#[inline(always)]
fn finish_lanes<const N: usize, const ALL: bool, const PASS: bool>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    terms: &PreparedTerms<N>,
    mass_kg: &[f64; N],
    start_fuel_flow_kg_s: &[f64; N],
    out: &mut PointLanes<N>,
) {
    let r = &aircraft.record;
    let det = options.deterioration_factor;
    let lcv = options.lower_calorific_value_j_kg;
    let per_q_s = &terms.per_q_s;
    let b_term = &terms.b_term;
    let flow_per_watt = &terms.flow_per_watt;
    let tau_per_newton = &terms.tau_per_newton;
    let sigma = &terms.sigma;

    // A of Eq. (13), thrust = A − B ṁ_f.
    let mut a_term = [0.0; N];
    for k in 0..N {
        // Eq. (9) lift, Eq. (16) lift coefficient, Eqs (39)–(45) with Cd₀ and K.
        let m = mass_kg[k];
        let g_n = out.gravity_m_s2[k];
        let cos_theta = terms.cos_climb_angle[k];
        let sin_theta = out.sin_climb_angle[k];
        let c_l = m * g_n * cos_theta * per_q_s[k];
        let (m_cc, x, cd_w) = wave_drag(aircraft, c_l, out.mach[k]);
        let cd = out.zero_lift_drag_coefficient[k]
            + out.lift_dependent_drag_factor[k] * c_l * c_l
            + cd_w;

        // Eq. (13) without the mass-loss term; cos θ/(L/D) written as cos θ Cd/C_L: one
        // division on the critical path, not two.
        a_term[k] = m * g_n * (cos_theta * cd / c_l + sin_theta)
            + m * terms.true_airspeed_rate_m_s2[k]
            + m * cos_theta * terms.tailwind_rate_m_s2[k];

        if ALL {
            out.crest_critical_mach[k] = m_cc;
            out.wave_drag_variable[k] = x;
            out.wave_drag_coefficient[k] = cd_w;
            out.lift_coefficient[k] = c_l;
            out.drag_coefficient[k] = cd;
            out.lift_to_drag[k] = c_l / cd;
            out.flags[k] |= flag_if(
                c_l > LOW_SPEED_MAX_LIFT_RATIO * r.c_l_do,
                ModelFlags::LIFT_ABOVE_MAXIMUM,
            );
        }
    }

    // Solve ṁ = g(ṁ) = T V/(det η(T) LCV) with T = A − B ṁ (Eqs 13, 17, 24, 19) by
    // Newton's method with the exact slope g' = −B (g/T)(1 − τ η'/η), η' = dη/dτ from
    // Eq. (24) or (C1): quadratic convergence, 2–3 iterations from ṁ = 0 (rarely 4),
    // and no stalling where η varies steeply with thrust (Appendix C region),
    // which a slope taken at fixed η suffers. A lane that has converged keeps its
    // values while the others finish; the last iterate reports g itself (computed
    // once, after the loop), so thrust, η and ṁ satisfy Eq. (19) exactly.
    // A lane starts from `start_fuel_flow_kg_s` where the thrust there is positive
    // (else from ṁ = 0, where the thrust is A: a start past the zero-thrust kink
    // would end the iteration at once).
    let mut fuel_flow = [0.0; N];
    for k in 0..N {
        let start = start_fuel_flow_kg_s[k];
        fuel_flow[k] = if a_term[k] - b_term[k] * start > 0.0 {
            start
        } else {
            0.0
        };
    }
    let mut it = MassLossIteration {
        fuel_flow,
        thrust: a_term,
        normalised_thrust: [0.0; N],
        map_efficiency: [0.0; N],
        done: [0; N],
        converged: [0; N],
        iterations: [0; N],
    };
    for _ in 0..MASS_LOSS_MAX_ITERATIONS {
        // T and τ of every lane at its ṁ first: where all lie within Eq. (24)'s range
        // (most chunks of a batch), the step needs neither Appendix C nor the hold
        // beyond τ = 1.8.
        let mut all_eq24 = u64::MAX;
        for k in 0..N {
            let th = a_term[k] - b_term[k] * it.fuel_flow[k];
            let tau = th * tau_per_newton[k];
            it.thrust[k] = th;
            it.normalised_thrust[k] = tau;
            all_eq24 &=
                lane_mask((EQ24_MIN_NORMALISED_THRUST..=EQ24_MAX_NORMALISED_THRUST).contains(&tau));
        }
        let all_done = if all_eq24 != 0 {
            it.step::<true>(terms, &out.best_efficiency)
        } else {
            it.step::<false>(terms, &out.best_efficiency)
        };
        if all_done != 0 {
            break;
        }
    }
    let MassLossIteration {
        fuel_flow,
        thrust,
        normalised_thrust,
        map_efficiency,
        done,
        converged,
        iterations,
    } = it;

    // The fuel flow, thrust and efficiency of each point: the converged g, or flight
    // idle (Section 7) whenever thrust is not positive, and as the floor in descent.
    let mut flight_idle = [0u64; N];
    let mut any_idle = 0;
    let mut fuel = [0.0; N];
    for k in 0..N {
        let g = thrust[k] * flow_per_watt[k] / map_efficiency[k];
        let ff = if converged[k] != 0 { g } else { fuel_flow[k] };
        let idle = out.flight_idle_fuel_flow_kg_s[k];
        let descending = terms.rate_of_climb_m_s[k] < 0.0;
        flight_idle[k] =
            lane_mask(thrust[k] <= 0.0 || (options.flight_idle_floor && descending && ff < idle));
        any_idle |= flight_idle[k];
        fuel[k] = if flight_idle[k] != 0 { idle } else { ff };
    }
    let mut th = thrust;
    let mut tau = normalised_thrust;
    let mut eta_map = map_efficiency;
    let mut eta_in_service = [0.0; N];
    if ALL {
        for k in 0..N {
            eta_in_service[k] = det * map_efficiency[k];
        }
    }
    // Only when some point is at flight idle (rare in a batch): its thrust, the map's
    // efficiency there, and the η_o of Eq. (1).
    if (ALL || PASS) && any_idle != 0 {
        for k in 0..N {
            let idle = out.flight_idle_fuel_flow_kg_s[k];
            let idle_thrust = a_term[k] - b_term[k] * idle;
            let engine = EngineAtMach {
                best_efficiency: out.best_efficiency[k],
                thrust_coefficient_at_best_efficiency: out.thrust_coefficient_at_best_efficiency[k],
                sigma: sigma[k],
            };
            let at_idle = engine.efficiency(if idle_thrust > 0.0 {
                idle_thrust * per_q_s[k]
            } else {
                0.0
            });
            // Eq. (1) defines η_o from thrust and fuel flow; at flight idle that is the
            // honest efficiency (the engine map of Eq. 24 does not set the fuel flow
            // there).
            let v = out.true_airspeed_m_s[k];
            let idle_eta = (idle_thrust.max(0.0) * v) / (idle * lcv);
            let at = flight_idle[k] != 0;
            th[k] = if at { idle_thrust } else { th[k] };
            tau[k] = if at {
                at_idle.normalised_thrust
            } else {
                tau[k]
            };
            eta_map[k] = if at {
                at_idle.overall_efficiency
            } else {
                eta_map[k]
            };
            eta_in_service[k] = if at { idle_eta } else { eta_in_service[k] };
        }
    }

    for k in 0..N {
        out.fuel_flow_kg_s[k] = fuel[k];
        if ALL {
            let not_positive = thrust[k] <= 0.0;
            let c_t = th[k] * per_q_s[k];
            out.flags[k] |= flag_if(done[k] == 0, ModelFlags::MASS_LOSS_NOT_CONVERGED)
                | flag_if(not_positive, ModelFlags::THRUST_NOT_POSITIVE)
                | flag_if(flight_idle[k] != 0, ModelFlags::FLIGHT_IDLE)
                | flag_if(
                    c_t > 0.0 && tau[k] < EQ24_MIN_NORMALISED_THRUST,
                    ModelFlags::THRUST_BELOW_EQ24_RANGE,
                )
                | flag_if(
                    tau[k] >= EQ24_MAX_NORMALISED_THRUST,
                    ModelFlags::THRUST_ABOVE_EQ24_RANGE,
                );
            out.thrust_n[k] = th[k];
            out.thrust_coefficient[k] = c_t;
            out.normalised_thrust[k] = tau[k];
            out.map_overall_efficiency[k] = eta_map[k];
            out.overall_efficiency_new[k] = eta_in_service[k] / det;
            out.overall_efficiency_in_service[k] = eta_in_service[k];
            out.flight_idle[k] = flight_idle[k] != 0;
            out.iterations[k] = iterations[k] as u32;
        } else if PASS {
            out.thrust_n[k] = th[k];
            out.map_overall_efficiency[k] = eta_map[k];
            out.flight_idle[k] = flight_idle[k] != 0;
        }
    }
}

/// The mass-loss iteration of [`finish_lanes`], lane by lane. Lane masks
/// (`lane_mask`): `done` (converged or thrust not positive), `converged`.
struct MassLossIteration<const N: usize> {
    fuel_flow: [f64; N],
    /// T and τ at `fuel_flow`, written by the caller before each step.
    thrust: [f64; N],
    normalised_thrust: [f64; N],
    /// η_o at that τ, written by the step.
    map_efficiency: [f64; N],
    done: [u64; N],
    converged: [u64; N],
    iterations: [u64; N],
}

impl<const N: usize> MassLossIteration<N> {
    /// One Newton step of every lane from its T and τ; returns all ones when every
    /// lane is done. `EQ24_ONLY`: every τ lies in 0.3 ≤ τ ≤ 1.8, where Eq. (24) alone
    /// gives h₀ and its slope (the bits of the general case there).
    // (The lane loop indexes many arrays by lane, the form the vectoriser turns into SIMD.)
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn step<const EQ24_ONLY: bool>(&mut self, terms: &PreparedTerms<N>, best: &[f64; N]) -> u64 {
        let mut all_done = u64::MAX;
        for k in 0..N {
            let active = self.done[k] == 0;
            let ff = self.fuel_flow[k];
            let th = self.thrust[k];
            let tau = self.normalised_thrust[k];
            // (τ ≥ 0.3 needs T > 0: τ is T times a positive factor.)
            let not_positive = !EQ24_ONLY && th <= 0.0;
            let (h0, slope) = if EQ24_ONLY {
                eq24_efficiency_with_slope(tau, terms.sigma[k])
            } else {
                normalised_efficiency_with_slope_from(
                    tau,
                    terms.sigma[k],
                    [
                        terms.appendix_c_h1[k],
                        terms.appendix_c_h2[k],
                        terms.appendix_c_h3[k],
                    ],
                )
            };
            let eta = best[k] * h0;
            let eta_slope = best[k] * slope;
            // The Newton step (g − ṁ)/(1 − g') with g = T c/η, c = V/(det LCV), and
            // g' = −B c (η − τ η')/η², over the common denominator: one division.
            let c = terms.flow_per_watt[k];
            let step = (th * c - ff * eta) * eta
                / (eta * eta + terms.b_flow_per_watt[k] * (eta - tau * eta_slope));
            let small = step.abs() <= MASS_LOSS_TOLERANCE * (ff + step);
            let update = active && !not_positive;
            self.iterations[k] += u64::from(active);
            // A finished lane keeps its ṁ, so it computes the same T, τ and η again:
            // they are written whatever the lane's state, as plain stores (a store of
            // "new or the old value" becomes a masked store, which later loads of the
            // array cannot forward from). A lane that ended with T ≤ 0 gets the τ and η
            // of that T, which only flight idle reads, and it replaces them.
            self.map_efficiency[k] = eta;
            // ṁ + 0 is ṁ (never −0: it starts at +0 and x + y is −0 only for two −0).
            let taken = f64::from_bits(step.to_bits() & lane_mask(update && !small));
            self.fuel_flow[k] = ff + taken;
            self.converged[k] |= lane_mask(update && small);
            self.done[k] |= lane_mask(not_positive || small);
            all_done &= self.done[k];
        }
        all_done
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;
    use crate::constants::{G_ISA_M_S2, LCV_JET_A1_J_KG};
    use crate::flight_idle::flight_idle_fuel_flow_kg_s;

    fn a320() -> &'static Aircraft {
        AircraftDatabase::embedded().get("A320").unwrap()
    }

    /// Random states over the model's whole envelope (and past the edges of the fits:
    /// low Mach, descents to flight idle, the Appendix C region), every type.
    fn random_checked_points(per_type: usize) -> Vec<(&'static Aircraft, CheckedPoint)> {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut uniform = move || {
            seed ^= seed >> 12;
            seed ^= seed << 25;
            seed ^= seed >> 27;
            (seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        let options = ModelOptions::default();
        let mut points = Vec::new();
        for a in AircraftDatabase::embedded().iter() {
            let (min_kg, max_kg) = a.mass_range_kg();
            for i in 0..per_type {
                let mut s = FlightState::steady(
                    min_kg + (max_kg - min_kg) * uniform(),
                    0.12 + 0.8 * uniform(),
                    -10.0 + 520.0 * uniform(),
                );
                s.rate_of_climb_m_s = 40.0 * uniform() - 22.0;
                s.true_airspeed_rate_m_s2 = 2.0 * uniform() - 1.0;
                s.tailwind_m_s = 100.0 * uniform() - 50.0;
                s.tailwind_rate_m_s2 = 0.4 * uniform() - 0.2;
                s.temperature = match i % 3 {
                    0 => AirTemperature::Isa,
                    1 => AirTemperature::IsaDeviation(40.0 * uniform() - 20.0),
                    _ => AirTemperature::Kelvin(200.0 + 90.0 * uniform()),
                };
                if i % 4 == 0 {
                    s.latitude_deg = Some(180.0 * uniform() - 90.0);
                }
                if let Ok(p) = check_point(a, &s, &options) {
                    points.push((a, p));
                }
            }
        }
        points
    }

    #[test]
    fn fuel_flow_checked_gives_the_bits_of_evaluate_checked() {
        let points = random_checked_points(1500);
        // Most states are valid, and they reach flight idle and the Appendix C region.
        assert!(points.len() > 67 * 1200, "{}", points.len());
        let (mut idle, mut low_thrust) = (0, 0);
        for options in [
            ModelOptions::default(),
            ModelOptions {
                flight_idle_floor: false,
                deterioration_factor: 1.0,
                ..ModelOptions::default()
            },
        ] {
            for (a, p) in &points {
                let full = evaluate_checked(a, p, &options);
                let ff = fuel_flow_checked(a, p, &options);
                assert_eq!(
                    ff.to_bits(),
                    full.fuel_flow_kg_s.to_bits(),
                    "{} {:?}: {ff:e} vs {:e}",
                    a.icao(),
                    p.state(),
                    full.fuel_flow_kg_s
                );
                idle += usize::from(full.flight_idle);
                low_thrust +=
                    usize::from(!full.flight_idle && full.efficiency.normalised_thrust < 0.3);
            }
        }
        assert!(idle > 10_000 && low_thrust > 1_000, "{idle} {low_thrust}");
    }

    /// Bitwise equality of two results, field by field (NaN-safe).
    fn same_bits(a: &PointResult, b: &PointResult) -> bool {
        let bits = |r: &PointResult| {
            let p = &r.polar;
            let e = &r.efficiency;
            (
                [
                    r.static_pressure_pa,
                    r.air_temperature_k,
                    r.density_kg_m3,
                    r.speed_of_sound_m_s,
                    r.dynamic_viscosity_pa_s,
                    r.true_airspeed_m_s,
                    r.gravity_m_s2,
                    r.climb_angle_rad,
                    r.reynolds_number,
                    p.skin_friction_coefficient,
                    p.zero_lift_drag_coefficient,
                    p.oswald_factor,
                    p.lift_dependent_drag_factor,
                    p.crest_critical_mach,
                    p.wave_drag_variable,
                    p.wave_drag_coefficient,
                    p.drag_coefficient,
                    p.lift_to_drag,
                    r.lift_coefficient,
                    r.drag_coefficient,
                    r.lift_to_drag,
                    r.thrust_n,
                    r.thrust_coefficient,
                    e.best_efficiency,
                    e.thrust_coefficient_at_best_efficiency,
                    e.normalised_thrust,
                    e.overall_efficiency,
                    r.overall_efficiency_new,
                    r.overall_efficiency_in_service,
                    r.fuel_flow_kg_s,
                    r.flight_idle_fuel_flow_kg_s,
                ]
                .map(f64::to_bits),
                r.flight_idle,
                r.flags,
                r.iterations,
            )
        };
        bits(a) == bits(b)
    }

    #[test]
    fn prepared_states_give_the_bits_of_evaluate_checked_at_every_mass() {
        // Random states of all 67 types, each prepared once and finished at its own
        // mass and at masses across the type's range (the RK4 stages), against the
        // whole kernel of `with_mass`; the lanes form as the batch would use it.
        let points = random_checked_points(300);
        assert!(points.len() > 67 * 240, "{}", points.len());
        let options = ModelOptions::default();
        let mut compared = 0;
        for chunk in points.chunks(crate::lanes::LANES) {
            let mut state = StateLanes::<{ crate::lanes::LANES }>::zeroed();
            for (k, (_, p)) in chunk.iter().enumerate() {
                state.set(k, p);
            }
            for (a, p) in chunk {
                let prepared = PreparedPoint::new(a, p, &options);
                assert!(same_bits(
                    &prepared.evaluate(a, &options),
                    &evaluate_checked(a, p, &options)
                ));
                assert_eq!(
                    prepared.fuel_flow_kg_s(a, &options).to_bits(),
                    fuel_flow_checked(a, p, &options).to_bits()
                );
                let (min_kg, max_kg) = a.mass_range_kg();
                for f in [0.0, 0.13, 0.5, 0.87, 1.0] {
                    let m = min_kg + f * (max_kg - min_kg);
                    let full = evaluate_checked(a, &p.with_mass(a, m).unwrap(), &options);
                    let at = prepared.evaluate_at(a, &options, m).unwrap();
                    assert!(
                        same_bits(&at, &full),
                        "{} {:?} at {m} kg",
                        a.icao(),
                        p.state()
                    );
                    let ff = prepared.fuel_flow_at(a, &options, m).unwrap();
                    assert_eq!(ff.to_bits(), full.fuel_flow_kg_s.to_bits());
                    let moved = prepared.with_mass(a, m).unwrap();
                    assert_eq!(moved.point().state().mass_kg, m);
                    assert!(same_bits(&moved.evaluate(a, &options), &full));
                    compared += 1;
                }
                // A mass out of the type's range is the error of `with_mass`.
                let heavy = 1.5 * max_kg;
                assert_eq!(
                    prepared.fuel_flow_at(a, &options, heavy).unwrap_err(),
                    p.with_mass(a, heavy).unwrap_err()
                );
            }
            // All lanes of one type share the aircraft: compare the lanes form where
            // the chunk is of one type.
            let a = chunk[0].0;
            if chunk.len() == crate::lanes::LANES && chunk.iter().all(|(b, _)| b.icao() == a.icao())
            {
                let prepared = PreparedLanes::new(a, &options, &state);
                let (min_kg, max_kg) = a.mass_range_kg();
                let masses =
                    std::array::from_fn(|k| min_kg + (k as f64 / 15.0) * (max_kg - min_kg));
                let mut out = PointLanes::zeroed();
                prepared.finish(a, &options, &masses, &mut out);
                for (k, (_, p)) in chunk.iter().enumerate() {
                    let full = evaluate_checked(a, &p.with_mass(a, masses[k]).unwrap(), &options);
                    assert!(same_bits(&out.result(k), &full));
                }
            }
        }
        assert!(compared > 67 * 240 * 5, "{compared}");
    }

    #[test]
    fn a320_cruise_fuel_flow_is_in_published_range() {
        // A320 at FL350, M0.78, 65 t: published total fuel flow ≈ 2.2–2.7 t/h.
        let r = evaluate(
            a320(),
            &FlightState::steady(65_000.0, 0.78, 350.0),
            &ModelOptions::default(),
        )
        .unwrap();
        let t_per_h = r.fuel_flow_kg_s * 3.6;
        assert!((2.2..2.7).contains(&t_per_h), "{t_per_h} t/h");
        assert!(r.flags.is_empty(), "{}", r.flags);
        assert!((15.0..19.0).contains(&r.lift_to_drag), "{}", r.lift_to_drag);
    }

    #[test]
    fn fuel_flow_satisfies_eq19_and_eq1() {
        let r = evaluate(
            a320(),
            &FlightState::steady(60_000.0, 0.76, 330.0),
            &ModelOptions::default(),
        )
        .unwrap();
        // Eq. (19): ṁ = (γ/2) (C_T/η) M³ p a S / LCV.
        let eq19 = 0.7 * r.thrust_coefficient / r.overall_efficiency_in_service
            * 0.76f64.powi(3)
            * r.static_pressure_pa
            * r.speed_of_sound_m_s
            * 122.4
            / LCV_JET_A1_J_KG;
        assert!((eq19 / r.fuel_flow_kg_s - 1.0).abs() < 1e-9);
        assert!((r.overall_efficiency_in_service / r.overall_efficiency_new - 0.975).abs() < 1e-12);
    }

    #[test]
    fn mass_loss_term_is_solved_self_consistently() {
        let s = FlightState::steady(65_000.0, 0.78, 350.0);
        let r = evaluate(a320(), &s, &ModelOptions::default()).unwrap();
        // Eq. (13) with the converged ṁ: T = m g (1/(L/D)) − V ṁ.
        let expected =
            65_000.0 * G_ISA_M_S2 / r.lift_to_drag - r.true_airspeed_m_s * r.fuel_flow_kg_s;
        assert!((r.thrust_n - expected).abs() < 1e-6 * expected);
        assert!(r.iterations >= 2 && r.iterations <= 4, "{}", r.iterations);
        // The term is small but not nothing: ~0.3–0.4 % of the thrust.
        let share = r.true_airspeed_m_s * r.fuel_flow_kg_s / r.thrust_n;
        assert!((0.002..0.006).contains(&share), "{share}");
    }

    #[test]
    fn climb_needs_more_thrust_and_descent_idles() {
        let opts = ModelOptions::default();
        let mut s = FlightState::steady(65_000.0, 0.6, 200.0);
        let level = evaluate(a320(), &s, &opts).unwrap();
        s.rate_of_climb_m_s = 10.0;
        let climb = evaluate(a320(), &s, &opts).unwrap();
        // Eq. (13): extra thrust ≈ m g sin θ.
        let extra = climb.thrust_n - level.thrust_n;
        let expected = 65_000.0 * G_ISA_M_S2 * 10.0 / climb.true_airspeed_m_s;
        assert!((extra / expected - 1.0).abs() < 0.02, "{extra} {expected}");
        s.rate_of_climb_m_s = -15.0;
        let descent = evaluate(a320(), &s, &opts).unwrap();
        assert!(descent.flight_idle && descent.flags.contains(ModelFlags::FLIGHT_IDLE));
        assert!((descent.fuel_flow_kg_s - flight_idle_fuel_flow_kg_s(a320(), 200.0)).abs() < 1e-15);
        // With the floor off, a shallow descent with positive thrust keeps Eq. (19).
        s.rate_of_climb_m_s = -3.0;
        let off = ModelOptions {
            flight_idle_floor: false,
            ..opts
        };
        let shallow = evaluate(a320(), &s, &off).unwrap();
        assert!(!shallow.flight_idle && shallow.thrust_n > 0.0);
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        let opts = ModelOptions::default();
        let good = FlightState::steady(65_000.0, 0.78, 350.0);
        let cases: [(&str, FlightState); 8] = [
            (
                "mass_kg",
                FlightState {
                    mass_kg: -1.0,
                    ..good
                },
            ),
            (
                "mass_kg",
                FlightState {
                    mass_kg: f64::NAN,
                    ..good
                },
            ),
            ("mach", FlightState { mach: 0.0, ..good }),
            (
                "mach",
                FlightState {
                    mach: 5e-324,
                    ..good
                },
            ),
            // 13.6 × MTOM: a unit slip, not an aircraft.
            (
                "mass_kg",
                FlightState {
                    mass_kg: 1.0e6,
                    ..good
                },
            ),
            (
                "mach",
                FlightState {
                    mach: f64::INFINITY,
                    ..good
                },
            ),
            (
                "flight_level",
                FlightState {
                    flight_level: f64::NAN,
                    ..good
                },
            ),
            (
                "air_temperature_k",
                FlightState {
                    temperature: AirTemperature::Kelvin(-5.0),
                    ..good
                },
            ),
        ];
        for (field, s) in cases {
            match evaluate(a320(), &s, &opts) {
                Err(e) => assert_eq!(e.field(), Some(field), "{e}"),
                other => panic!("{field}: {other:?}"),
            }
        }
        let bad_opts = ModelOptions {
            deterioration_factor: f64::NAN,
            ..opts
        };
        assert!(evaluate(a320(), &good, &bad_opts).is_err());
    }

    #[test]
    fn warm_air_and_latitude_change_the_answer_as_physics_says() {
        let opts = ModelOptions::default();
        let base = FlightState::steady(65_000.0, 0.78, 350.0);
        let isa = evaluate(a320(), &base, &opts).unwrap();
        let warm = evaluate(
            a320(),
            &FlightState {
                temperature: AirTemperature::IsaDeviation(15.0),
                ..base
            },
            &opts,
        )
        .unwrap();
        // Same Mach and pressure: same C_L; faster TAS, so more fuel per second.
        assert!((warm.lift_coefficient - isa.lift_coefficient).abs() < 1e-12);
        assert!(warm.true_airspeed_m_s > isa.true_airspeed_m_s);
        assert!(warm.fuel_flow_kg_s > isa.fuel_flow_kg_s);
        // At the equator g is ~0.3 % below (g_SL)_ISA at FL350 → less lift needed.
        let eq = evaluate(
            a320(),
            &FlightState {
                latitude_deg: Some(0.0),
                ..base
            },
            &opts,
        )
        .unwrap();
        let ratio = eq.gravity_m_s2 / G_ISA_M_S2;
        assert!((ratio - 0.9941).abs() < 5e-4, "{ratio}");
        let constant = ModelOptions {
            constant_gravity: true,
            ..opts
        };
        let c = evaluate(
            a320(),
            &FlightState {
                latitude_deg: Some(0.0),
                ..base
            },
            &constant,
        )
        .unwrap();
        assert_eq!(c.gravity_m_s2, G_ISA_M_S2);
    }

    #[test]
    fn mass_loss_newton_converges_everywhere_in_three_or_four_steps() {
        // Across aircraft, speeds, levels and climb rates, including the Appendix C
        // region near zero thrust where η changes steeply with thrust.
        let opts = ModelOptions::default();
        let mut low_thrust = 0;
        for code in ["A320", "B77W", "E190", "A388", "CRJ9"] {
            let a = crate::aircraft::AircraftDatabase::embedded()
                .get(code)
                .unwrap();
            for i in 0..12 {
                for j in 0..10 {
                    for roc in [-12.0, -8.0, -4.0, 0.0, 6.0, 15.0] {
                        let mut s = FlightState::steady(
                            a.mtom_kg * 0.75,
                            0.25 + 0.05 * i as f64,
                            20.0 + 40.0 * j as f64,
                        );
                        s.rate_of_climb_m_s = roc;
                        let Ok(r) = evaluate(a, &s, &opts) else {
                            continue;
                        };
                        assert!(
                            !r.flags.contains(ModelFlags::MASS_LOSS_NOT_CONVERGED),
                            "{code} {s:?}"
                        );
                        if r.flags.contains(ModelFlags::THRUST_NOT_POSITIVE) {
                            continue;
                        }
                        assert!(r.iterations <= 4, "{code} {s:?}: {}", r.iterations);
                        low_thrust += usize::from(r.efficiency.normalised_thrust < 0.3);
                        // Eq. (13) holds at the reported ṁ to the iteration's tolerance.
                        let a_term = r.thrust_n + (r.true_airspeed_m_s) * r.fuel_flow_kg_s;
                        let scale = a_term.abs().max(r.true_airspeed_m_s * r.fuel_flow_kg_s);
                        let expected = s.mass_kg
                            * r.gravity_m_s2
                            * (r.climb_angle_rad.cos() / r.lift_to_drag + r.climb_angle_rad.sin());
                        assert!(
                            (a_term - expected).abs() < 1e-9 * scale,
                            "{code} {s:?}: {a_term} vs {expected}"
                        );
                    }
                }
            }
        }
        assert!(
            low_thrust > 50,
            "the grid reaches the Appendix C region: {low_thrust}"
        );
    }
}
