//! The point model of `performance`, evaluated for several points at once.
//!
//! This is the one implementation of Sections 2, 6 and 7 (Eqs 4, 8–9, 13, 16–19, 24,
//! 65, 66): `performance::evaluate` runs it with one lane, the batch paths with
//! [`LANES`]. Each stage is a loop over the lanes with no branches (the equations'
//! cases become selects) and no library calls (`math::exp`/`math::ln`), so the compiler
//! turns it into SIMD code; the points are independent, so the Newton iteration of one
//! hides the division latency of another. Inputs are checked before they get here
//! (`performance::check_point`): the kernel itself cannot fail.

use crate::aerodynamics::{drag_polar, reynolds_number, DragPolar};
use crate::aircraft::Aircraft;
use crate::atmosphere::{
    density_kg_m3, dynamic_viscosity_pa_s, pressure_from_flight_level, speed_of_sound_m_s,
};
use crate::constants::GAMMA;
use crate::engine::{
    normalised_efficiency_with_slope, Efficiency, EngineAtMach, EQ24_MAX_NORMALISED_THRUST,
    EQ24_MIN_NORMALISED_THRUST, MIN_ENGINE_MACH,
};
use crate::flags::ModelFlags;
use crate::flight_idle::flight_idle_fuel_flow_kg_s;
use crate::performance::{
    vertical_acceleration_m_s2, FlightState, ModelOptions, PointResult, CLEAN_CONFIGURATION_MIN_FL,
    LOW_SPEED_MAX_LIFT_RATIO,
};

/// Points evaluated together by the batch paths: two AVX-512 or four AVX2 registers per
/// quantity. One register's worth would leave the Newton step waiting on its division;
/// with several independent registers in flight the processor overlaps them (measured
/// on the batch kernel with AVX-512: 8 lanes 27, 16 lanes 32, 32 lanes 33 M points/s).
pub const LANES: usize = 16;

/// Convergence test of the mass-loss iteration (relative change of ṁ_f): far below the
/// model's own accuracy (a few per cent); 2–3 Newton steps, rarely 4 (measured over
/// 2.8 M random states of all 67 types).
pub const MASS_LOSS_TOLERANCE: f64 = 1e-10;
/// Iterations after which a point is flagged `MASS_LOSS_NOT_CONVERGED`.
pub const MASS_LOSS_MAX_ITERATIONS: u32 = 20;

/// Declares a struct of `[T; N]` arrays with a constructor that fills them with zeros.
macro_rules! lane_arrays {
    ($(#[$meta:meta])* pub struct $name:ident {
        $($(#[$field_meta:meta])* $field:ident: $ty:ty = $zero:expr,)*
    }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy)]
        pub struct $name<const N: usize> {
            $($(#[$field_meta])* pub $field: [$ty; N],)*
        }

        impl<const N: usize> $name<N> {
            /// Every lane zero.
            pub fn zeroed() -> Self {
                $name { $($field: [$zero; N],)* }
            }
        }
    };
}

lane_arrays! {
    /// N checked flight states, one array per quantity (SI).
    pub struct StateLanes {
        mass_kg: f64 = 0.0,
        mach: f64 = 0.0,
        flight_level: f64 = 0.0,
        /// Static air temperature, resolved from the state's `AirTemperature`, K.
        air_temperature_k: f64 = 0.0,
        rate_of_climb_m_s: f64 = 0.0,
        true_airspeed_rate_m_s2: f64 = 0.0,
        tailwind_m_s: f64 = 0.0,
        tailwind_rate_m_s2: f64 = 0.0,
        /// Net vertical acceleration g_n (Eq. 7 or the constant), m/s².
        gravity_m_s2: f64 = 0.0,
    }
}

impl<const N: usize> StateLanes<N> {
    /// Puts a state, checked by `check_point`, into lane `k`.
    #[inline]
    pub fn set(&mut self, k: usize, state: &FlightState, options: &ModelOptions) {
        self.mass_kg[k] = state.mass_kg;
        self.mach[k] = state.mach;
        self.flight_level[k] = state.flight_level;
        self.air_temperature_k[k] = state.temperature.at_flight_level(state.flight_level);
        self.rate_of_climb_m_s[k] = state.rate_of_climb_m_s;
        self.true_airspeed_rate_m_s2[k] = state.true_airspeed_rate_m_s2;
        self.tailwind_m_s[k] = state.tailwind_m_s;
        self.tailwind_rate_m_s2[k] = state.tailwind_rate_m_s2;
        self.gravity_m_s2[k] = vertical_acceleration_m_s2(state, options);
    }

    /// Copies lane `from` into lane `to` (fills lanes whose row failed its checks, so
    /// that every lane computes on valid numbers).
    #[inline]
    pub fn copy_lane(&mut self, from: usize, to: usize) {
        self.mass_kg[to] = self.mass_kg[from];
        self.mach[to] = self.mach[from];
        self.flight_level[to] = self.flight_level[from];
        self.air_temperature_k[to] = self.air_temperature_k[from];
        self.rate_of_climb_m_s[to] = self.rate_of_climb_m_s[from];
        self.true_airspeed_rate_m_s2[to] = self.true_airspeed_rate_m_s2[from];
        self.tailwind_m_s[to] = self.tailwind_m_s[from];
        self.tailwind_rate_m_s2[to] = self.tailwind_rate_m_s2[from];
        self.gravity_m_s2[to] = self.gravity_m_s2[from];
    }
}

lane_arrays! {
    /// Everything `PointResult` holds, for N points, one array per quantity. The names
    /// are those of `PointResult`, flattened (the polar's and the efficiency's fields
    /// at the top level).
    pub struct PointLanes {
        mach: f64 = 0.0,
        static_pressure_pa: f64 = 0.0,
        air_temperature_k: f64 = 0.0,
        density_kg_m3: f64 = 0.0,
        speed_of_sound_m_s: f64 = 0.0,
        dynamic_viscosity_pa_s: f64 = 0.0,
        true_airspeed_m_s: f64 = 0.0,
        gravity_m_s2: f64 = 0.0,
        /// sin θ of Eq. (4); `climb_angle_rad` takes the arcsine only when asked.
        sin_climb_angle: f64 = 0.0,
        reynolds_number: f64 = 0.0,
        skin_friction_coefficient: f64 = 0.0,
        zero_lift_drag_coefficient: f64 = 0.0,
        oswald_factor: f64 = 0.0,
        lift_dependent_drag_factor: f64 = 0.0,
        crest_critical_mach: f64 = 0.0,
        wave_drag_variable: f64 = 0.0,
        wave_drag_coefficient: f64 = 0.0,
        lift_coefficient: f64 = 0.0,
        drag_coefficient: f64 = 0.0,
        lift_to_drag: f64 = 0.0,
        thrust_n: f64 = 0.0,
        thrust_coefficient: f64 = 0.0,
        best_efficiency: f64 = 0.0,
        thrust_coefficient_at_best_efficiency: f64 = 0.0,
        normalised_thrust: f64 = 0.0,
        /// η_o of the engine map (Eq. 24 or C1) before deterioration.
        map_overall_efficiency: f64 = 0.0,
        overall_efficiency: f64 = 0.0,
        overall_efficiency_in_service: f64 = 0.0,
        fuel_flow_kg_s: f64 = 0.0,
        flight_idle_fuel_flow_kg_s: f64 = 0.0,
        flight_idle: bool = false,
        flags: u32 = 0,
        iterations: u32 = 0,
    }
}

impl<const N: usize> PointLanes<N> {
    /// Climb gradient θ of lane `k`, rad (Eq. 4).
    #[inline]
    pub fn climb_angle_rad(&self, k: usize) -> f64 {
        // Level flight, the common case, without the library call.
        let sin = self.sin_climb_angle[k];
        if sin == 0.0 {
            sin
        } else {
            sin.asin()
        }
    }

    /// Lane `k` as a `PointResult`.
    #[inline]
    pub fn result(&self, k: usize) -> PointResult {
        PointResult {
            static_pressure_pa: self.static_pressure_pa[k],
            air_temperature_k: self.air_temperature_k[k],
            density_kg_m3: self.density_kg_m3[k],
            speed_of_sound_m_s: self.speed_of_sound_m_s[k],
            dynamic_viscosity_pa_s: self.dynamic_viscosity_pa_s[k],
            true_airspeed_m_s: self.true_airspeed_m_s[k],
            gravity_m_s2: self.gravity_m_s2[k],
            climb_angle_rad: self.climb_angle_rad(k),
            reynolds_number: self.reynolds_number[k],
            polar: DragPolar {
                skin_friction_coefficient: self.skin_friction_coefficient[k],
                zero_lift_drag_coefficient: self.zero_lift_drag_coefficient[k],
                oswald_factor: self.oswald_factor[k],
                lift_dependent_drag_factor: self.lift_dependent_drag_factor[k],
                crest_critical_mach: self.crest_critical_mach[k],
                wave_drag_variable: self.wave_drag_variable[k],
                wave_drag_coefficient: self.wave_drag_coefficient[k],
                drag_coefficient: self.drag_coefficient[k],
                lift_to_drag: self.lift_to_drag[k],
            },
            lift_coefficient: self.lift_coefficient[k],
            drag_coefficient: self.drag_coefficient[k],
            lift_to_drag: self.lift_to_drag[k],
            thrust_n: self.thrust_n[k],
            thrust_coefficient: self.thrust_coefficient[k],
            efficiency: Efficiency {
                best_efficiency: self.best_efficiency[k],
                thrust_coefficient_at_best_efficiency: self.thrust_coefficient_at_best_efficiency
                    [k],
                normalised_thrust: self.normalised_thrust[k],
                overall_efficiency: self.map_overall_efficiency[k],
            },
            overall_efficiency: self.overall_efficiency[k],
            overall_efficiency_in_service: self.overall_efficiency_in_service[k],
            fuel_flow_kg_s: self.fuel_flow_kg_s[k],
            flight_idle_fuel_flow_kg_s: self.flight_idle_fuel_flow_kg_s[k],
            flight_idle: self.flight_idle[k],
            flags: ModelFlags(self.flags[k]),
            iterations: self.iterations[k],
        }
    }
}

/// `bit` when `condition`, else 0 (a select, not a branch).
#[inline(always)]
fn flag_if(condition: bool, bit: ModelFlags) -> u32 {
    if condition {
        bit.bits()
    } else {
        0
    }
}

/// Evaluates N checked points (`options` checked too). Every lane of `out` is written.
#[inline(always)]
pub fn evaluate_lanes<const N: usize>(
    aircraft: &Aircraft,
    options: &ModelOptions,
    s: &StateLanes<N>,
    out: &mut PointLanes<N>,
) {
    let r = &aircraft.record;
    let det = options.deterioration_factor;
    let lcv = options.lower_calorific_value_j_kg;

    // Terms of Eq. (13), thrust = A − B ṁ_f, and the per-point constants of the
    // iteration.
    let mut a_term = [0.0; N];
    let mut b_term = [0.0; N];
    let mut flow_per_watt = [0.0; N];
    let mut tau_per_newton = [0.0; N];
    let mut q_s = [0.0; N];
    let mut per_q_s = [0.0; N];
    let per_watt = 1.0 / (det * lcv);
    let mut sigma = [0.0; N];

    for k in 0..N {
        // Air: pressure from the flight level by definition, temperature as given.
        let fl = s.flight_level[k];
        let p = pressure_from_flight_level(fl);
        let t = s.air_temperature_k[k];
        let a = speed_of_sound_m_s(t);
        let mu = dynamic_viscosity_pa_s(t);
        let mach = s.mach[k];
        let v = mach * a;

        // Eq. (4): climb gradient (|sin θ| < ½ checked by `check_point`).
        let sin_theta = s.rate_of_climb_m_s[k] / v;
        let cos_theta = (1.0 - sin_theta * sin_theta).sqrt();

        // Eq. (9) lift, Eq. (16) lift coefficient, Eq. (34) Reynolds number, Eqs (30)–(45).
        let m = s.mass_kg[k];
        let g_n = s.gravity_m_s2[k];
        // Eq. (16) with 1/(q S) computed once: C_L, C_T and τ all divide by it.
        q_s[k] = 0.5 * GAMMA * p * mach * mach * r.wing_area_m2;
        per_q_s[k] = 1.0 / q_s[k];
        let c_l = m * g_n * cos_theta * per_q_s[k];
        let re = reynolds_number(aircraft.reference_length_m, mach, p, a, mu);
        let polar = drag_polar(aircraft, c_l, mach, re);

        // Eq. (13) without the mass-loss term; cos θ/(L/D) written as cos θ Cd/C_L: one
        // division on the critical path, not two.
        a_term[k] = m * g_n * (cos_theta * polar.drag_coefficient / c_l + sin_theta)
            + m * s.true_airspeed_rate_m_s2[k]
            + m * cos_theta * s.tailwind_rate_m_s2[k];
        b_term[k] = v + cos_theta * s.tailwind_m_s[k];
        let engine = EngineAtMach::new(aircraft, mach);
        // Divisions by quantities fixed for the point, done once, off the iteration's
        // critical path.
        flow_per_watt[k] = v * per_watt;
        tau_per_newton[k] = per_q_s[k] / engine.thrust_coefficient_at_best_efficiency;
        sigma[k] = engine.sigma;

        out.mach[k] = mach;
        out.static_pressure_pa[k] = p;
        out.air_temperature_k[k] = t;
        out.density_kg_m3[k] = density_kg_m3(p, t);
        out.speed_of_sound_m_s[k] = a;
        out.dynamic_viscosity_pa_s[k] = mu;
        out.true_airspeed_m_s[k] = v;
        out.gravity_m_s2[k] = g_n;
        out.sin_climb_angle[k] = sin_theta;
        out.reynolds_number[k] = re;
        out.skin_friction_coefficient[k] = polar.skin_friction_coefficient;
        out.zero_lift_drag_coefficient[k] = polar.zero_lift_drag_coefficient;
        out.oswald_factor[k] = polar.oswald_factor;
        out.lift_dependent_drag_factor[k] = polar.lift_dependent_drag_factor;
        out.crest_critical_mach[k] = polar.crest_critical_mach;
        out.wave_drag_variable[k] = polar.wave_drag_variable;
        out.wave_drag_coefficient[k] = polar.wave_drag_coefficient;
        out.lift_coefficient[k] = c_l;
        out.drag_coefficient[k] = polar.drag_coefficient;
        out.lift_to_drag[k] = polar.lift_to_drag;
        out.best_efficiency[k] = engine.best_efficiency;
        out.thrust_coefficient_at_best_efficiency[k] = engine.thrust_coefficient_at_best_efficiency;
        out.flight_idle_fuel_flow_kg_s[k] = flight_idle_fuel_flow_kg_s(aircraft, fl);
        out.flags[k] = flag_if(
            fl < CLEAN_CONFIGURATION_MIN_FL,
            ModelFlags::BELOW_CLEAN_ALTITUDE,
        ) | flag_if(mach < MIN_ENGINE_MACH, ModelFlags::MACH_BELOW_RANGE)
            | flag_if(mach > r.m_mo, ModelFlags::MACH_ABOVE_MMO)
            | flag_if(
                c_l > LOW_SPEED_MAX_LIFT_RATIO * r.c_l_do,
                ModelFlags::LIFT_ABOVE_MAXIMUM,
            );
    }

    // Solve ṁ = g(ṁ) = T V/(det η(T) LCV) with T = A − B ṁ (Eqs 13, 17, 24, 19) by
    // Newton's method with the exact slope g' = −B (g/T)(1 − τ η'/η), η' = dη/dτ from
    // Eq. (24) or (C1): quadratic convergence, 2–3 iterations from ṁ = 0 (rarely 4),
    // and no stalling where η varies steeply with thrust (Appendix C region),
    // which a slope taken at fixed η suffers. A lane that has converged keeps its
    // values while the others finish; the last iterate reports g itself, so thrust, η
    // and ṁ satisfy Eq. (19) exactly.
    let mut fuel_flow = [0.0; N];
    let mut thrust = a_term;
    let mut normalised_thrust = [0.0; N];
    let mut map_efficiency = [0.0; N];
    let mut done = [false; N];
    let mut iterations = [0u32; N];
    for _ in 0..MASS_LOSS_MAX_ITERATIONS {
        for k in 0..N {
            let active = !done[k];
            let ff = fuel_flow[k];
            let th = a_term[k] - b_term[k] * ff;
            let not_positive = th <= 0.0;
            let tau = th * tau_per_newton[k];
            let (h0, slope) = normalised_efficiency_with_slope(tau, sigma[k]);
            let best = out.best_efficiency[k];
            let eta = best * h0;
            let eta_slope = best * slope;
            // The Newton step (g − ṁ)/(1 − g') with g = T c/η, c = V/(det LCV), and
            // g' = −B c (η − τ η')/η², over the common denominator: one division.
            let c = flow_per_watt[k];
            let step =
                (th * c - ff * eta) * eta / (eta * eta + b_term[k] * c * (eta - tau * eta_slope));
            let small = step.abs() <= MASS_LOSS_TOLERANCE * (ff + step);
            let update = active && !not_positive;
            iterations[k] += u32::from(active);
            thrust[k] = if active { th } else { thrust[k] };
            normalised_thrust[k] = if update { tau } else { normalised_thrust[k] };
            map_efficiency[k] = if update { eta } else { map_efficiency[k] };
            fuel_flow[k] = if update && small {
                th * c / eta
            } else if update {
                ff + step
            } else {
                ff
            };
            done[k] = done[k] || not_positive || small;
        }
        if done.iter().all(|&d| d) {
            break;
        }
    }

    for k in 0..N {
        let idle = out.flight_idle_fuel_flow_kg_s[k];
        let converged_thrust = thrust[k];
        // Section 7: flight idle whenever thrust is not positive, and as the floor in
        // descent.
        let descending = s.rate_of_climb_m_s[k] < 0.0;
        let not_positive = converged_thrust <= 0.0;
        let flight_idle =
            not_positive || (options.flight_idle_floor && descending && fuel_flow[k] < idle);
        let ff = if flight_idle { idle } else { fuel_flow[k] };
        let idle_thrust = a_term[k] - b_term[k] * idle;
        let th = if flight_idle {
            idle_thrust
        } else {
            converged_thrust
        };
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
        let tau = if flight_idle {
            at_idle.normalised_thrust
        } else {
            normalised_thrust[k]
        };
        let eta_map = if flight_idle {
            at_idle.overall_efficiency
        } else {
            map_efficiency[k]
        };
        let c_t = th * per_q_s[k];
        // Eq. (1) defines η_o from thrust and fuel flow; at flight idle that is the
        // honest efficiency (the engine map of Eq. 24 does not set the fuel flow there).
        let v = out.true_airspeed_m_s[k];
        let eta_in_service = if flight_idle {
            (th.max(0.0) * v) / (ff * lcv)
        } else {
            det * eta_map
        };
        out.flags[k] |= flag_if(!done[k], ModelFlags::MASS_LOSS_NOT_CONVERGED)
            | flag_if(not_positive, ModelFlags::THRUST_NOT_POSITIVE)
            | flag_if(flight_idle, ModelFlags::FLIGHT_IDLE)
            | flag_if(
                c_t > 0.0 && tau < EQ24_MIN_NORMALISED_THRUST,
                ModelFlags::THRUST_BELOW_EQ24_RANGE,
            )
            | flag_if(
                tau >= EQ24_MAX_NORMALISED_THRUST,
                ModelFlags::THRUST_ABOVE_EQ24_RANGE,
            );
        out.thrust_n[k] = th;
        out.thrust_coefficient[k] = c_t;
        out.normalised_thrust[k] = tau;
        out.map_overall_efficiency[k] = eta_map;
        out.overall_efficiency[k] = eta_in_service / det;
        out.overall_efficiency_in_service[k] = eta_in_service;
        out.fuel_flow_kg_s[k] = ff;
        out.flight_idle[k] = flight_idle;
        out.iterations[k] = iterations[k];
    }
}
