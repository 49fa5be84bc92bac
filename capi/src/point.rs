//! One flight point: the C flight state, options and result, and `psm_point_evaluate`.
//!
//! Optional inputs have an explicit selector rather than a NaN sentinel (NaN is always
//! an error): `speed_kind` picks which speed field is read, `temperature_kind` which
//! temperature field, and `has_latitude` / `has_ground_track` (0 or 1) whether those
//! fields are read. Fields not selected are ignored and may hold anything.

use super::aircraft::{handle, PsmAircraft};
use super::args::{flag, input, output, positive};
use super::status::{guard, guard_value, Failure, PsmStatus};
use psmodel::air_data::Airspeed;
use psmodel::atmosphere::pressure_from_flight_level;
use psmodel::error::ModelError;
use psmodel::performance::evaluate;
use psmodel::point::{
    validate_state, AirTemperature, FlightState, GroundTrack, ModelOptions, PointResult,
};

/// Which speed field of `PsmFlightState` gives the airspeed.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmSpeedKind {
    /// `mach`: flight Mach number.
    Mach = 0,
    /// `true_airspeed_m_s` (Eq. B4 with the point's air temperature).
    TrueAirspeed = 1,
    /// `calibrated_airspeed_m_s` (Eqs B5 and B2 with the point's static pressure).
    CalibratedAirspeed = 2,
    /// `equivalent_airspeed_m_s` (Eq. B7 with the point's static pressure).
    EquivalentAirspeed = 3,
}

/// Which temperature field of `PsmFlightState` gives the static air temperature.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmTemperatureKind {
    /// The ISA temperature at the flight level (both temperature fields ignored).
    Isa = 0,
    /// ISA plus `isa_deviation_k`.
    IsaDeviation = 1,
    /// `air_temperature_k`, a measured or forecast static air temperature.
    StaticAirTemperature = 2,
}

/// The state of the aircraft at one instant (Section 6's inputs). Start from
/// `psm_flight_state_steady` and change what you need.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PsmFlightState {
    /// Instantaneous total aircraft mass, kg (0 < m ≤ 2e6).
    pub mass_kg: f64,
    /// Flight level FL: pressure altitude in hundreds of feet (−20 to 650).
    pub flight_level: f64,
    /// One of `PsmSpeedKind`: which of the next four fields is read.
    pub speed_kind: u32,
    /// One of `PsmTemperatureKind`: which temperature field is read.
    pub temperature_kind: u32,
    /// Flight Mach number (0 < M ≤ 0.99), read when speed_kind is PSM_SPEED_KIND_MACH.
    pub mach: f64,
    /// True airspeed, m/s, read when speed_kind is PSM_SPEED_KIND_TRUE_AIRSPEED.
    pub true_airspeed_m_s: f64,
    /// Calibrated airspeed, m/s, read when speed_kind is PSM_SPEED_KIND_CALIBRATED_AIRSPEED.
    pub calibrated_airspeed_m_s: f64,
    /// Equivalent airspeed, m/s, read when speed_kind is PSM_SPEED_KIND_EQUIVALENT_AIRSPEED.
    pub equivalent_airspeed_m_s: f64,
    /// Deviation from the ISA temperature, K (−80 to 80), read when temperature_kind is
    /// PSM_TEMPERATURE_KIND_ISA_DEVIATION.
    pub isa_deviation_k: f64,
    /// Static air temperature, K (150 to 350), read when temperature_kind is
    /// PSM_TEMPERATURE_KIND_STATIC_AIR_TEMPERATURE.
    pub air_temperature_k: f64,
    /// True (geometric) rate of climb dh/dt, m/s, negative in descent (−150 to 150).
    pub rate_of_climb_m_s: f64,
    /// Rate of change of true airspeed dV/dt, m/s² (−30 to 30).
    pub true_airspeed_rate_m_s2: f64,
    /// Tail-wind component along the heading V_tw, m/s (Eq. 12; −250 to 250).
    pub tailwind_m_s: f64,
    /// Rate of change of the tail-wind component dV_w/dt, m/s² (Eq. 13; −30 to 30).
    pub tailwind_rate_m_s2: f64,
    /// 1: `latitude_deg` is given and gravity follows Appendix A; 0: constant
    /// (g_SL)_ISA = 9.80665 m/s².
    pub has_latitude: u32,
    /// 1: `groundspeed_m_s` and `track_deg` are given for the Eötvös term of Eq. (7)
    /// (needs has_latitude = 1); 0: no Eötvös term.
    pub has_ground_track: u32,
    /// Geodetic latitude, degrees (−90 to 90), read when has_latitude = 1.
    pub latitude_deg: f64,
    /// Ground speed, m/s (0 to 600), read when has_ground_track = 1.
    pub groundspeed_m_s: f64,
    /// Ground track from true North, degrees (−360 to 720), read when has_ground_track = 1.
    pub track_deg: f64,
}

/// Choices the paper leaves open. Start from `psm_options_default`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PsmOptions {
    /// In-service multiplier on η_o, Eq. (66), dimensionless (0.5 to 1; default 0.975).
    pub deterioration_factor: f64,
    /// Lower calorific value of the fuel, J/kg (3e7 to 1.5e8; default 43.13e6, Jet A-1).
    pub lower_calorific_value_j_kg: f64,
    /// 1: raise the fuel flow to flight idle in descent (Section 7; default); 0: do not.
    pub flight_idle_floor: u32,
    /// 1: ignore the latitude and use g = 9.80665 m/s² everywhere; 0: local gravity
    /// when a latitude is given (default).
    pub constant_gravity: u32,
}

/// Everything computed at one point, SI units. Quantities without a unit are
/// dimensionless.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PsmPointResult {
    /// Flight Mach number used (given, or from the given airspeed).
    pub mach: f64,
    /// Static pressure p from the flight level (Eqs 50–51), Pa.
    pub static_pressure_pa: f64,
    /// Static air temperature T, K.
    pub air_temperature_k: f64,
    /// Air density ρ, kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound a, m/s.
    pub speed_of_sound_m_s: f64,
    /// Dynamic viscosity μ (Sutherland), Pa·s.
    pub dynamic_viscosity_pa_s: f64,
    /// True airspeed V, m/s.
    pub true_airspeed_m_s: f64,
    /// Net vertical acceleration g_n used in Eqs (8)–(9), m/s².
    pub gravity_m_s2: f64,
    /// Climb gradient θ (Eq. 4), rad.
    pub climb_angle_rad: f64,
    /// Aircraft Reynolds number R^ac, Eq. (34).
    pub reynolds_number: f64,
    /// Mean skin-friction coefficient C_F, Eq. (33).
    pub skin_friction_coefficient: f64,
    /// Zero-lift drag coefficient Cd₀ = ψ₀ C_F, Eq. (32).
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
    /// Lift coefficient C_L, Eqs (9) and (16).
    pub lift_coefficient: f64,
    /// Drag coefficient Cd, Eq. (39).
    pub drag_coefficient: f64,
    /// Lift-to-drag ratio L/D, Eq. (45).
    pub lift_to_drag: f64,
    /// Total required net thrust, Eq. (13), N.
    pub thrust_n: f64,
    /// Total thrust coefficient C_T, Eq. (17).
    pub thrust_coefficient: f64,
    /// Best overall efficiency at this Mach number (η_o)_B, Eq. (27).
    pub best_overall_efficiency: f64,
    /// Thrust coefficient of best efficiency (C_T)_ηB, Eq. (28).
    pub thrust_coefficient_at_best_efficiency: f64,
    /// Normalised thrust τ = C_T/(C_T)_ηB, Eq. (22).
    pub normalised_thrust: f64,
    /// η_o read from the engine map (Eq. 24 or C1) at this thrust, before deterioration.
    pub map_overall_efficiency: f64,
    /// η_o before deterioration, consistent with the fuel flow by Eq. (1) (equal to
    /// map_overall_efficiency except at flight idle).
    pub overall_efficiency_new: f64,
    /// In-service η_o, Eq. (66): the value that gives the fuel flow through Eq. (19).
    pub overall_efficiency_in_service: f64,
    /// Total fuel mass flow, Eq. (19) or flight idle, kg/s.
    pub fuel_flow_kg_s: f64,
    /// Flight-idle fuel flow at this flight level, Eq. (65), kg/s.
    pub flight_idle_fuel_flow_kg_s: f64,
    /// 1 when the fuel flow was set to flight idle (Section 7), else 0.
    pub flight_idle: u32,
    /// Out-of-model conditions: a bit-set of `PsmModelFlag` values (0 = none).
    pub model_flags: u32,
    /// Iterations of the mass-loss term of Eq. (13).
    pub iterations: u32,
}

/// The one list of result quantities: C name, C type, the value from the core's
/// `PointResult` and the Mach number used, and the value from lane `k` of the batch
/// kernel's `PointLanes`. Used for `PsmPointResult` and for every
/// column of `PsmBatchOutput`, so the two cannot drift apart.
macro_rules! with_result_fields {
    ($callback:ident!($($args:tt)*)) => {
        $callback! { $($args)*;
            f64 mach = |_r: &PointResult, m: f64| m,
                |l: &PointLanes<LANES>, k: usize| l.mach[k];
            f64 static_pressure_pa = |r: &PointResult, _m: f64| r.static_pressure_pa,
                |l: &PointLanes<LANES>, k: usize| l.static_pressure_pa[k];
            f64 air_temperature_k = |r: &PointResult, _m: f64| r.air_temperature_k,
                |l: &PointLanes<LANES>, k: usize| l.air_temperature_k[k];
            f64 density_kg_m3 = |r: &PointResult, _m: f64| r.density_kg_m3,
                |l: &PointLanes<LANES>, k: usize| l.density_kg_m3[k];
            f64 speed_of_sound_m_s = |r: &PointResult, _m: f64| r.speed_of_sound_m_s,
                |l: &PointLanes<LANES>, k: usize| l.speed_of_sound_m_s[k];
            f64 dynamic_viscosity_pa_s = |r: &PointResult, _m: f64| r.dynamic_viscosity_pa_s,
                |l: &PointLanes<LANES>, k: usize| l.dynamic_viscosity_pa_s[k];
            f64 true_airspeed_m_s = |r: &PointResult, _m: f64| r.true_airspeed_m_s,
                |l: &PointLanes<LANES>, k: usize| l.true_airspeed_m_s[k];
            f64 gravity_m_s2 = |r: &PointResult, _m: f64| r.gravity_m_s2,
                |l: &PointLanes<LANES>, k: usize| l.gravity_m_s2[k];
            f64 climb_angle_rad = |r: &PointResult, _m: f64| r.climb_angle_rad,
                |l: &PointLanes<LANES>, k: usize| l.climb_angle_rad(k);
            f64 reynolds_number = |r: &PointResult, _m: f64| r.reynolds_number,
                |l: &PointLanes<LANES>, k: usize| l.reynolds_number[k];
            f64 skin_friction_coefficient = |r: &PointResult, _m: f64| r.polar.skin_friction_coefficient,
                |l: &PointLanes<LANES>, k: usize| l.skin_friction_coefficient[k];
            f64 zero_lift_drag_coefficient = |r: &PointResult, _m: f64| r.polar.zero_lift_drag_coefficient,
                |l: &PointLanes<LANES>, k: usize| l.zero_lift_drag_coefficient[k];
            f64 oswald_factor = |r: &PointResult, _m: f64| r.polar.oswald_factor,
                |l: &PointLanes<LANES>, k: usize| l.oswald_factor[k];
            f64 lift_dependent_drag_factor = |r: &PointResult, _m: f64| r.polar.lift_dependent_drag_factor,
                |l: &PointLanes<LANES>, k: usize| l.lift_dependent_drag_factor[k];
            f64 crest_critical_mach = |r: &PointResult, _m: f64| r.polar.crest_critical_mach,
                |l: &PointLanes<LANES>, k: usize| l.crest_critical_mach[k];
            f64 wave_drag_variable = |r: &PointResult, _m: f64| r.polar.wave_drag_variable,
                |l: &PointLanes<LANES>, k: usize| l.wave_drag_variable[k];
            f64 wave_drag_coefficient = |r: &PointResult, _m: f64| r.polar.wave_drag_coefficient,
                |l: &PointLanes<LANES>, k: usize| l.wave_drag_coefficient[k];
            f64 lift_coefficient = |r: &PointResult, _m: f64| r.lift_coefficient,
                |l: &PointLanes<LANES>, k: usize| l.lift_coefficient[k];
            f64 drag_coefficient = |r: &PointResult, _m: f64| r.drag_coefficient,
                |l: &PointLanes<LANES>, k: usize| l.drag_coefficient[k];
            f64 lift_to_drag = |r: &PointResult, _m: f64| r.lift_to_drag,
                |l: &PointLanes<LANES>, k: usize| l.lift_to_drag[k];
            f64 thrust_n = |r: &PointResult, _m: f64| r.thrust_n,
                |l: &PointLanes<LANES>, k: usize| l.thrust_n[k];
            f64 thrust_coefficient = |r: &PointResult, _m: f64| r.thrust_coefficient,
                |l: &PointLanes<LANES>, k: usize| l.thrust_coefficient[k];
            f64 best_overall_efficiency = |r: &PointResult, _m: f64| r.efficiency.best_efficiency,
                |l: &PointLanes<LANES>, k: usize| l.best_efficiency[k];
            f64 thrust_coefficient_at_best_efficiency = |r: &PointResult, _m: f64| r.efficiency.thrust_coefficient_at_best_efficiency,
                |l: &PointLanes<LANES>, k: usize| l.thrust_coefficient_at_best_efficiency[k];
            f64 normalised_thrust = |r: &PointResult, _m: f64| r.efficiency.normalised_thrust,
                |l: &PointLanes<LANES>, k: usize| l.normalised_thrust[k];
            f64 map_overall_efficiency = |r: &PointResult, _m: f64| r.efficiency.overall_efficiency,
                |l: &PointLanes<LANES>, k: usize| l.map_overall_efficiency[k];
            f64 overall_efficiency_new = |r: &PointResult, _m: f64| r.overall_efficiency_new,
                |l: &PointLanes<LANES>, k: usize| l.overall_efficiency_new[k];
            f64 overall_efficiency_in_service = |r: &PointResult, _m: f64| r.overall_efficiency_in_service,
                |l: &PointLanes<LANES>, k: usize| l.overall_efficiency_in_service[k];
            f64 fuel_flow_kg_s = |r: &PointResult, _m: f64| r.fuel_flow_kg_s,
                |l: &PointLanes<LANES>, k: usize| l.fuel_flow_kg_s[k];
            f64 flight_idle_fuel_flow_kg_s = |r: &PointResult, _m: f64| r.flight_idle_fuel_flow_kg_s,
                |l: &PointLanes<LANES>, k: usize| l.flight_idle_fuel_flow_kg_s[k];
            u32 flight_idle = |r: &PointResult, _m: f64| u32::from(r.flight_idle),
                |l: &PointLanes<LANES>, k: usize| u32::from(l.flight_idle[k]);
            u32 model_flags = |r: &PointResult, _m: f64| r.flags.bits(),
                |l: &PointLanes<LANES>, k: usize| l.flags[k];
            u32 iterations = |r: &PointResult, _m: f64| r.iterations,
                |l: &PointLanes<LANES>, k: usize| l.iterations[k];
        }
    };
}
pub(crate) use with_result_fields;

macro_rules! build_result {
    ($r:expr, $m:expr; $($ty:ident $name:ident = $value:expr, $lane:expr;)*) => {
        PsmPointResult { $($name: ($value)($r, $m),)* }
    };
}

impl PsmPointResult {
    /// The C result from the core's result and the Mach number used.
    #[inline(always)]
    pub fn from_core(r: &PointResult, mach: f64) -> PsmPointResult {
        with_result_fields!(build_result!(r, mach))
    }
}

impl PsmOptions {
    /// The core options (0/1 flags checked here; the values by `ModelOptions::validate`,
    /// which `evaluate` calls).
    #[inline(always)]
    pub fn to_core(&self) -> Result<ModelOptions, Failure> {
        Ok(ModelOptions {
            deterioration_factor: self.deterioration_factor,
            lower_calorific_value_j_kg: self.lower_calorific_value_j_kg,
            flight_idle_floor: flag(self.flight_idle_floor, "options.flight_idle_floor")?,
            constant_gravity: flag(self.constant_gravity, "options.constant_gravity")?,
        })
    }

    /// The core options, fully checked (for calls that evaluate many points).
    pub fn to_core_checked(&self) -> Result<ModelOptions, Failure> {
        let o = self.to_core()?;
        o.validate()?;
        Ok(o)
    }

    pub fn from_core(o: &ModelOptions) -> PsmOptions {
        PsmOptions {
            deterioration_factor: o.deterioration_factor,
            lower_calorific_value_j_kg: o.lower_calorific_value_j_kg,
            flight_idle_floor: u32::from(o.flight_idle_floor),
            constant_gravity: u32::from(o.constant_gravity),
        }
    }
}

/// The speed kind for a code, or an error naming `field`.
pub(crate) fn speed_kind(code: u32, field: &str) -> Result<PsmSpeedKind, Failure> {
    match code {
        0 => Ok(PsmSpeedKind::Mach),
        1 => Ok(PsmSpeedKind::TrueAirspeed),
        2 => Ok(PsmSpeedKind::CalibratedAirspeed),
        3 => Ok(PsmSpeedKind::EquivalentAirspeed),
        other => Err(Failure::argument(format!(
            "{field} = {other} is invalid (allowed: 0 Mach, 1 true, 2 calibrated, \
             3 equivalent airspeed)"
        ))),
    }
}

impl PsmSpeedKind {
    /// The C field (and batch column) name of this speed.
    pub const fn field(self) -> &'static str {
        match self {
            PsmSpeedKind::Mach => "mach",
            PsmSpeedKind::TrueAirspeed => "true_airspeed_m_s",
            PsmSpeedKind::CalibratedAirspeed => "calibrated_airspeed_m_s",
            PsmSpeedKind::EquivalentAirspeed => "equivalent_airspeed_m_s",
        }
    }

    /// The core's airspeed of this kind.
    pub fn airspeed(self, value: f64) -> Airspeed {
        match self {
            PsmSpeedKind::Mach => Airspeed::Mach(value),
            PsmSpeedKind::TrueAirspeed => Airspeed::TrueAirspeedMS(value),
            PsmSpeedKind::CalibratedAirspeed => Airspeed::CalibratedAirspeedMS(value),
            PsmSpeedKind::EquivalentAirspeed => Airspeed::EquivalentAirspeedMS(value),
        }
    }
}

/// Sets `state.mach` from a speed of the given kind (the rest of the state as read).
///
/// The state is not checked here: the core's checks (`check_point`) do that once, and
/// [`speed_error`] turns their verdict on a Mach number from an airspeed into one
/// about the airspeed the caller gave.
#[inline(always)]
pub(crate) fn set_speed(
    state: &mut FlightState,
    kind: PsmSpeedKind,
    value: f64,
) -> Result<(), Failure> {
    if kind == PsmSpeedKind::Mach {
        state.mach = value;
        return Ok(());
    }
    set_airspeed(state, kind, value)
}

/// `set_speed` for the three airspeeds (out of line: the Mach case is the hot one).
#[inline(never)]
fn set_airspeed(state: &mut FlightState, kind: PsmSpeedKind, value: f64) -> Result<(), Failure> {
    positive(kind.field(), value, 1.0e3, "0 < airspeed <= 1000 m/s")?;
    let fl = state.flight_level;
    // NaN or nonsense for a bad flight level or temperature: `speed_error` reports
    // those as such.
    state.mach = kind.airspeed(value).mach(
        pressure_from_flight_level(fl),
        state.temperature.at_flight_level(fl),
    );
    Ok(())
}

/// The failure for a state whose speed was given as `kind` and `value` and that the
/// core's checks rejected with `error`.
///
/// For an airspeed, a bad flight level or temperature is reported as such and not as
/// a bad speed (the rest of the state is checked with a stand-in Mach), and a Mach
/// number out of range is reported against the airspeed the caller gave.
#[cold]
pub(crate) fn speed_error(
    state: &FlightState,
    kind: PsmSpeedKind,
    value: f64,
    error: ModelError,
) -> Failure {
    let ModelError::InvalidInput {
        field: "mach",
        value: mach,
        allowed,
    } = error
    else {
        return error.into();
    };
    if kind == PsmSpeedKind::Mach {
        return error.into();
    }
    let stand_in = FlightState {
        mach: 0.5,
        ..*state
    };
    if let Err(other) = validate_state(&stand_in) {
        return other.into();
    }
    Failure::out_of_range(
        kind.field(),
        value,
        &format!("a speed whose Mach number ({mach}) is in {allowed}"),
    )
}

impl PsmFlightState {
    /// The speed kind and the value of the selected speed field.
    #[inline(always)]
    pub(crate) fn speed(&self) -> Result<(PsmSpeedKind, f64), Failure> {
        let kind = speed_kind(self.speed_kind, "state.speed_kind")?;
        let value = match kind {
            PsmSpeedKind::Mach => self.mach,
            PsmSpeedKind::TrueAirspeed => self.true_airspeed_m_s,
            PsmSpeedKind::CalibratedAirspeed => self.calibrated_airspeed_m_s,
            PsmSpeedKind::EquivalentAirspeed => self.equivalent_airspeed_m_s,
        };
        Ok((kind, value))
    }

    /// Evaluates this state: `psm_point_evaluate`'s work, shared with `psm_limits_check`.
    pub(crate) fn evaluate(
        &self,
        aircraft: &psmodel::Aircraft,
        options: &ModelOptions,
    ) -> Result<(FlightState, PointResult), Failure> {
        let s = self.to_core()?;
        match evaluate(aircraft, &s, options) {
            Ok(r) => Ok((s, r)),
            Err(e) => {
                let (kind, value) = self.speed()?;
                Err(speed_error(&s, kind, value, e))
            }
        }
    }

    /// The core flight state (selectors and flags checked; values checked by the core,
    /// whose errors `speed_error` refines).
    #[inline(always)]
    pub fn to_core(&self) -> Result<FlightState, Failure> {
        let temperature = match self.temperature_kind {
            0 => AirTemperature::Isa,
            1 => AirTemperature::IsaDeviation(self.isa_deviation_k),
            2 => AirTemperature::Kelvin(self.air_temperature_k),
            other => {
                return Err(Failure::argument(format!(
                    "state.temperature_kind = {other} is invalid (allowed: 0 ISA, \
                     1 ISA deviation, 2 static air temperature)"
                )))
            }
        };
        let (kind, speed) = self.speed()?;
        let latitude_deg = if flag(self.has_latitude, "state.has_latitude")? {
            Some(self.latitude_deg)
        } else {
            None
        };
        let ground_track = if flag(self.has_ground_track, "state.has_ground_track")? {
            if latitude_deg.is_none() {
                return Err(Failure::argument(
                    "state.has_ground_track = 1 needs has_latitude = 1 (the Eötvös term of \
                     Eq. 7 depends on the latitude)",
                ));
            }
            Some(GroundTrack {
                groundspeed_m_s: self.groundspeed_m_s,
                track_deg: self.track_deg,
            })
        } else {
            None
        };
        let mut state = FlightState {
            mass_kg: self.mass_kg,
            mach: self.mach,
            flight_level: self.flight_level,
            temperature,
            rate_of_climb_m_s: self.rate_of_climb_m_s,
            true_airspeed_rate_m_s2: self.true_airspeed_rate_m_s2,
            tailwind_m_s: self.tailwind_m_s,
            tailwind_rate_m_s2: self.tailwind_rate_m_s2,
            latitude_deg,
            ground_track,
        };
        set_speed(&mut state, kind, speed)?;
        Ok(state)
    }
}

/// Steady, level, still-air flight in ISA with constant gravity at a mass (kg), Mach
/// number and flight level; every other field zero. Values are checked when the state
/// is evaluated, not here.
#[no_mangle]
pub extern "C" fn psm_flight_state_steady(
    mass_kg: f64,
    mach: f64,
    flight_level: f64,
) -> PsmFlightState {
    let state = PsmFlightState {
        mass_kg,
        flight_level,
        speed_kind: PsmSpeedKind::Mach as u32,
        temperature_kind: PsmTemperatureKind::Isa as u32,
        mach,
        true_airspeed_m_s: 0.0,
        calibrated_airspeed_m_s: 0.0,
        equivalent_airspeed_m_s: 0.0,
        isa_deviation_k: 0.0,
        air_temperature_k: 0.0,
        rate_of_climb_m_s: 0.0,
        true_airspeed_rate_m_s2: 0.0,
        tailwind_m_s: 0.0,
        tailwind_rate_m_s2: 0.0,
        has_latitude: 0,
        has_ground_track: 0,
        latitude_deg: 0.0,
        groundspeed_m_s: 0.0,
        track_deg: 0.0,
    };
    guard_value("psm_flight_state_steady", state, || state)
}

/// The default options: deterioration 0.975, LCV 43.13 MJ/kg, flight-idle floor on,
/// local gravity when a latitude is given.
#[no_mangle]
pub extern "C" fn psm_options_default() -> PsmOptions {
    let o = PsmOptions::from_core(&ModelOptions::default());
    guard_value("psm_options_default", o, || o)
}

/// Evaluates one flight point (Sections 2–7): lift, drag, thrust, engine efficiency and
/// fuel flow. On success `*result` is written; on failure it is left unchanged and the
/// status says why (`PSM_ERR_OUT_OF_RANGE` names the field, value and range).
///
/// Thread-safe: `aircraft` is only read.
///
/// # Safety
/// Each pointer must be NULL or valid for its type (`aircraft` a live handle).
#[no_mangle]
pub unsafe extern "C" fn psm_point_evaluate(
    aircraft: *const PsmAircraft,
    state: *const PsmFlightState,
    options: *const PsmOptions,
    result: *mut PsmPointResult,
) -> PsmStatus {
    guard("psm_point_evaluate", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        // SAFETY: forwarded contract.
        let state = unsafe { input(state, "state") }?;
        // SAFETY: forwarded contract.
        let o = unsafe { input(options, "options") }?.to_core()?;
        let out = output(result, "result")?;
        let (s, r) = state.evaluate(a, &o)?;
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(PsmPointResult::from_core(&r, s.mach)) };
        Ok(())
    })
}
