//! The point model's data laid out for SIMD: N points at a time, one array per
//! quantity. `performance::evaluate_points` runs the equations over these arrays; the
//! one-point path uses N = 1, the batch paths [`LANES`].

use crate::aerodynamics::DragPolar;
use crate::engine::Efficiency;
use crate::flags::ModelFlags;
use crate::point::{CheckedPoint, PointResult};

/// Points evaluated together by the batch paths: two AVX-512 or four AVX2 registers per
/// quantity. One register's worth would leave the Newton step waiting on its division;
/// with several independent registers in flight the processor overlaps them (the lane
/// loops are interleaved two registers at a time, `.cargo/config.toml`; figures in
/// `benches/README.md`).
pub const LANES: usize = 16;

/// Declares a struct of `[T; N]` arrays with a constructor that fills them with zeros.
macro_rules! lane_arrays {
    ($(#[$meta:meta])* pub struct $name:ident {
        $($(#[$field_meta:meta])* $field:ident: $ty:ty = $zero:expr,)*
    }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $name<const N: usize> {
            $($(#[$field_meta])* pub $field: [$ty; N],)*
        }

        impl<const N: usize> $name<N> {
            /// Every lane zero.
            #[inline]
            pub fn zeroed() -> Self {
                $name { $($field: [$zero; N],)* }
            }

            /// Lane `k` alone, as one-lane arrays.
            #[inline(always)]
            pub fn lane(&self, k: usize) -> $name<1> {
                $name { $($field: [self.$field[k]],)* }
            }

            /// Lanes `0..M` alone (M ≤ N).
            #[inline(always)]
            pub fn head<const M: usize>(&self) -> $name<M> {
                let mut h = $name::<M>::zeroed();
                $(h.$field.copy_from_slice(&self.$field[..M]);)*
                h
            }

            /// Lanes `0..M` (M ≤ N) set to those of `from`, the others kept.
            #[inline(always)]
            pub fn set_head<const M: usize>(&mut self, from: &$name<M>) {
                $(self.$field[..M].copy_from_slice(&from.$field);)*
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
        /// Speed of sound, m/s, and true airspeed M a, m/s (Eq. B4).
        speed_of_sound_m_s: f64 = 0.0,
        true_airspeed_m_s: f64 = 0.0,
        rate_of_climb_m_s: f64 = 0.0,
        /// sin θ = (dh/dt)/V of Eq. (4), computed once by the checks (the climb-angle
        /// test) and reused by the equations.
        sin_climb_angle: f64 = 0.0,
        true_airspeed_rate_m_s2: f64 = 0.0,
        tailwind_m_s: f64 = 0.0,
        tailwind_rate_m_s2: f64 = 0.0,
        /// Net vertical acceleration g_n (Eq. 7 or the constant), m/s².
        gravity_m_s2: f64 = 0.0,
    }
}

impl<const N: usize> StateLanes<N> {
    /// Puts a checked point into lane `k`.
    #[inline(always)]
    pub fn set(&mut self, k: usize, point: &CheckedPoint) {
        let state = point.state();
        self.mass_kg[k] = state.mass_kg;
        self.mach[k] = state.mach;
        self.flight_level[k] = state.flight_level;
        self.air_temperature_k[k] = point.air_temperature_k();
        self.speed_of_sound_m_s[k] = point.speed_of_sound_m_s();
        self.true_airspeed_m_s[k] = point.true_airspeed_m_s();
        self.rate_of_climb_m_s[k] = state.rate_of_climb_m_s;
        self.sin_climb_angle[k] = point.sin_climb_angle();
        self.true_airspeed_rate_m_s2[k] = state.true_airspeed_rate_m_s2;
        self.tailwind_m_s[k] = state.tailwind_m_s;
        self.tailwind_rate_m_s2[k] = state.tailwind_rate_m_s2;
        self.gravity_m_s2[k] = point.gravity_m_s2();
    }

    /// Copies lane `from` into lane `to` (fills lanes whose row failed its checks, so
    /// that every lane computes on valid numbers).
    #[inline]
    pub fn copy_lane(&mut self, from: usize, to: usize) {
        self.mass_kg[to] = self.mass_kg[from];
        self.mach[to] = self.mach[from];
        self.flight_level[to] = self.flight_level[from];
        self.air_temperature_k[to] = self.air_temperature_k[from];
        self.speed_of_sound_m_s[to] = self.speed_of_sound_m_s[from];
        self.true_airspeed_m_s[to] = self.true_airspeed_m_s[from];
        self.rate_of_climb_m_s[to] = self.rate_of_climb_m_s[from];
        self.sin_climb_angle[to] = self.sin_climb_angle[from];
        self.true_airspeed_rate_m_s2[to] = self.true_airspeed_rate_m_s2[from];
        self.tailwind_m_s[to] = self.tailwind_m_s[from];
        self.tailwind_rate_m_s2[to] = self.tailwind_rate_m_s2[from];
        self.gravity_m_s2[to] = self.gravity_m_s2[from];
    }
}

lane_arrays! {
    /// The inputs of the net vertical acceleration g_n (Eq. 7 with Appendix A) of N
    /// states, for `gravity::vertical_acceleration_lanes`.
    pub struct GravityLanes {
        latitude_deg: f64 = 0.0,
        flight_level: f64 = 0.0,
        /// Ground speed and track of the Eötvös term (both zero without a track).
        groundspeed_m_s: f64 = 0.0,
        track_deg: f64 = 0.0,
        /// False: the constant (g_SL)_ISA (no latitude, or `constant_gravity`).
        local: bool = false,
    }
}

lane_arrays! {
    /// The intermediate terms of N states that do not depend on the mass, computed once
    /// by `performance::prepare_points` for every mass `performance::finish_points`
    /// evaluates them at.
    pub struct PreparedTerms {
        /// cos θ of Eq. (4).
        cos_climb_angle: f64 = 0.0,
        /// 1/(q S) of Eq. (16): C_L, C_T and τ all divide by q S.
        per_q_s: f64 = 0.0,
        /// B of Eq. (13), T = A − B ṁ_f: V + cos θ V_tw.
        b_term: f64 = 0.0,
        /// V/(det LCV), the fuel flow per watt of T/η (Eq. 19 with Eq. 66).
        flow_per_watt: f64 = 0.0,
        /// B V/(det LCV), of the Newton step's denominator.
        b_flow_per_watt: f64 = 0.0,
        /// 1/(q S (C_T)_ηB): τ per newton of thrust (Eqs 17, 22).
        tau_per_newton: f64 = 0.0,
        /// Σ of Eq. (26) and the Appendix C coefficients h₁, h₂, h₃ at Σ (Eqs C3–C5),
        /// one array each (the Newton step reads them lane by lane).
        sigma: f64 = 0.0,
        appendix_c_h1: f64 = 0.0,
        appendix_c_h2: f64 = 0.0,
        appendix_c_h3: f64 = 0.0,
        true_airspeed_rate_m_s2: f64 = 0.0,
        tailwind_rate_m_s2: f64 = 0.0,
        /// Below zero the flight-idle floor applies (Section 7).
        rate_of_climb_m_s: f64 = 0.0,
    }
}

/// N states prepared for evaluation at any masses (`performance::prepare_points`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedLanes<const N: usize> {
    /// The outputs that do not depend on the mass (air, Reynolds number, Cd₀, K, the
    /// engine's normalising values, flight idle, the flags of the state); the others
    /// zero.
    pub outputs: PointLanes<N>,
    pub terms: PreparedTerms<N>,
}

impl<const N: usize> PreparedLanes<N> {
    /// Lane `k` alone: the preparation of that lane's state by itself (each lane is
    /// computed on its own, so its bits are those of a one-lane preparation).
    #[inline(always)]
    pub fn lane(&self, k: usize) -> PreparedLanes<1> {
        PreparedLanes {
            outputs: self.outputs.lane(k),
            terms: self.terms.lane(k),
        }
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
        overall_efficiency_new: f64 = 0.0,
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
            overall_efficiency_new: self.overall_efficiency_new[k],
            overall_efficiency_in_service: self.overall_efficiency_in_service[k],
            fuel_flow_kg_s: self.fuel_flow_kg_s[k],
            flight_idle_fuel_flow_kg_s: self.flight_idle_fuel_flow_kg_s[k],
            flight_idle: self.flight_idle[k],
            flags: ModelFlags(self.flags[k]),
            iterations: self.iterations[k],
        }
    }
}
