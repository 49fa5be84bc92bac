//! The vocabulary of one flight point: the state (Section 6's inputs), the options the
//! paper leaves open, the result, and the checks that turn a state into a
//! [`CheckedPoint`], the only thing the equations (`performance`) accept.

use crate::aerodynamics::DragPolar;
use crate::aircraft::Aircraft;
use crate::atmosphere::{isa_temperature_k, speed_of_sound_m_s};
use crate::constants::*;
use crate::engine::Efficiency;
use crate::error::ModelError;
use crate::flags::ModelFlags;
use crate::gravity::vertical_acceleration_m_s2;
use crate::lanes::GravityLanes;
use crate::ranges;
use serde::{Deserialize, Serialize};

/// How the air temperature of a point is given.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum AirTemperature {
    /// The ISA temperature at the flight level.
    #[default]
    Isa,
    /// ISA plus a deviation, K.
    IsaDeviation(f64),
    /// A measured or forecast static air temperature, K.
    Kelvin(f64),
}

impl AirTemperature {
    /// The static air temperature at a flight level, K.
    #[inline]
    pub fn at_flight_level(self, flight_level: f64) -> f64 {
        match self {
            AirTemperature::Isa => isa_temperature_k(flight_level),
            AirTemperature::IsaDeviation(d) => isa_temperature_k(flight_level) + d,
            AirTemperature::Kelvin(t) => t,
        }
    }
}

/// Ground speed and track, for the Eötvös term of Eq. (7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GroundTrack {
    pub groundspeed_m_s: f64,
    /// Ground track β_t from true North, degrees.
    pub track_deg: f64,
}

/// The state of the aircraft at one instant: everything Section 6 lists as input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlightState {
    /// Instantaneous total aircraft mass m, kg.
    pub mass_kg: f64,
    /// Flight Mach number M∞.
    pub mach: f64,
    /// Flight level FL (pressure altitude in hundreds of feet).
    pub flight_level: f64,
    /// Static air temperature.
    pub temperature: AirTemperature,
    /// True (geometric) rate of climb dh/dt, m/s (negative in descent).
    pub rate_of_climb_m_s: f64,
    /// Rate of change of true airspeed dV∞/dt, m/s².
    pub true_airspeed_rate_m_s2: f64,
    /// Tail-wind component V_tw along the heading, Eq. (12), m/s.
    pub tailwind_m_s: f64,
    /// Rate of change of the tail-wind component dV_w/dt, m/s² (Eq. 13).
    pub tailwind_rate_m_s2: f64,
    /// Geodetic latitude, degrees; `None` uses the constant (g_SL)_ISA.
    pub latitude_deg: Option<f64>,
    /// Ground speed and track for the Eötvös correction (used with a latitude).
    pub ground_track: Option<GroundTrack>,
}

impl FlightState {
    /// Steady, level, still-air flight in ISA with constant g.
    pub fn steady(mass_kg: f64, mach: f64, flight_level: f64) -> Self {
        FlightState {
            mass_kg,
            mach,
            flight_level,
            temperature: AirTemperature::Isa,
            rate_of_climb_m_s: 0.0,
            true_airspeed_rate_m_s2: 0.0,
            tailwind_m_s: 0.0,
            tailwind_rate_m_s2: 0.0,
            latitude_deg: None,
            ground_track: None,
        }
    }
}

/// Choices the paper leaves open, with the defaults an aerodynamicist would pick.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModelOptions {
    /// In-service multiplier on η_o, Eq. (66) (default 0.975: 2.5 % deterioration).
    pub deterioration_factor: f64,
    /// Lower calorific value of the fuel, J/kg (default 43.13 MJ/kg, Jet A-1).
    pub lower_calorific_value_j_kg: f64,
    /// Raise the fuel flow to flight idle when descending (Section 7). Default true.
    pub flight_idle_floor: bool,
    /// Ignore the latitude and use g = (g_SL)_ISA everywhere. Default false.
    pub constant_gravity: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            deterioration_factor: DEFAULT_DETERIORATION_FACTOR,
            lower_calorific_value_j_kg: LCV_JET_A1_J_KG,
            flight_idle_floor: true,
            constant_gravity: false,
        }
    }
}

impl ModelOptions {
    /// Checks the option values (each names itself in the error).
    pub fn validate(&self) -> Result<(), ModelError> {
        ranges::DETERIORATION_FACTOR.check(self.deterioration_factor)?;
        ranges::LOWER_CALORIFIC_VALUE_J_KG.check(self.lower_calorific_value_j_kg)?;
        Ok(())
    }
}

/// Everything computed at one point (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PointResult {
    /// Static pressure p∞ from the flight level, Pa.
    pub static_pressure_pa: f64,
    /// Static air temperature T∞, K.
    pub air_temperature_k: f64,
    /// Air density ρ∞, kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound a∞, m/s.
    pub speed_of_sound_m_s: f64,
    /// Dynamic viscosity μ∞, Pa·s.
    pub dynamic_viscosity_pa_s: f64,
    /// True airspeed V∞, m/s.
    pub true_airspeed_m_s: f64,
    /// Net vertical acceleration g_n used in Eqs (8)–(9), m/s².
    pub gravity_m_s2: f64,
    /// Climb gradient θ, rad (Eq. 4).
    pub climb_angle_rad: f64,
    /// Aircraft Reynolds number R^ac, Eq. (34).
    pub reynolds_number: f64,
    /// Drag polar quantities, Eqs (32)–(45).
    pub polar: DragPolar,
    /// Lift coefficient C_L, Eqs (9) and (16).
    pub lift_coefficient: f64,
    /// Drag coefficient Cd, Eq. (39).
    pub drag_coefficient: f64,
    /// Lift-to-drag ratio, Eq. (45).
    pub lift_to_drag: f64,
    /// Total required net thrust n·F_n, Eq. (13), N.
    pub thrust_n: f64,
    /// Total thrust coefficient C_T, Eq. (17).
    pub thrust_coefficient: f64,
    /// Engine efficiency quantities, Eqs (22)–(29).
    pub efficiency: Efficiency,
    /// η_o before deterioration (Eq. 24 or C1; consistent with Eq. 1 at flight idle).
    pub overall_efficiency_new: f64,
    /// In-service η_o, Eq. (66): the value that gives the fuel flow through Eq. (19).
    pub overall_efficiency_in_service: f64,
    /// Total fuel mass flow ṁ_f, Eq. (19) (or flight idle), kg/s.
    pub fuel_flow_kg_s: f64,
    /// Flight-idle fuel flow at this flight level, Eq. (65), kg/s.
    pub flight_idle_fuel_flow_kg_s: f64,
    /// True when the fuel flow was set to flight idle.
    pub flight_idle: bool,
    /// Out-of-model conditions.
    pub flags: ModelFlags,
    /// Iterations of the mass-loss term of Eq. (13).
    pub iterations: u32,
}

/// Checks one flight state; every error names the field, the value and the range
/// (`ranges`), the first failing field in the order of the struct.
pub fn validate_state(state: &FlightState) -> Result<(), ModelError> {
    validated_temperature_k(state).map(|_| ())
}

/// `validate_state`, returning the static air temperature it resolved, K.
#[inline]
fn validated_temperature_k(state: &FlightState) -> Result<f64, ModelError> {
    ranges::MASS_KG.check(state.mass_kg)?;
    validated_temperature_except_mass_k(state)
}

/// `validated_temperature_k` without the mass: the checks of every other field.
#[inline]
fn validated_temperature_except_mass_k(state: &FlightState) -> Result<f64, ModelError> {
    ranges::MACH.check(state.mach)?;
    ranges::FLIGHT_LEVEL.check(state.flight_level)?;
    match state.temperature {
        AirTemperature::Isa => {}
        AirTemperature::IsaDeviation(d) => {
            ranges::ISA_DEVIATION_K.check(d)?;
        }
        AirTemperature::Kelvin(t) => {
            ranges::AIR_TEMPERATURE_K.check(t)?;
        }
    }
    let t = state.temperature.at_flight_level(state.flight_level);
    ranges::AIR_TEMPERATURE_K.check(t)?;
    ranges::RATE_OF_CLIMB_M_S.check(state.rate_of_climb_m_s)?;
    ranges::TRUE_AIRSPEED_RATE_M_S2.check(state.true_airspeed_rate_m_s2)?;
    ranges::TAILWIND_M_S.check(state.tailwind_m_s)?;
    ranges::TAILWIND_RATE_M_S2.check(state.tailwind_rate_m_s2)?;
    if let Some(lat) = state.latitude_deg {
        ranges::LATITUDE_DEG.check(lat)?;
    }
    if let Some(g) = state.ground_track {
        ranges::GROUNDSPEED_M_S.check(g.groundspeed_m_s)?;
        ranges::TRACK_DEG.check(g.track_deg)?;
    }
    Ok(t)
}

/// A flight state that passed [`check_point`], with what the checks computed: the air
/// temperature, speed of sound and true airspeed (Eq. B4) and the net vertical
/// acceleration g_n of Eqs (8)–(9). The equations take only this, so they cannot fail
/// and nothing is resolved twice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckedPoint {
    state: FlightState,
    air_temperature_k: f64,
    speed_of_sound_m_s: f64,
    true_airspeed_m_s: f64,
    sin_climb_angle: f64,
    gravity_m_s2: f64,
}

impl CheckedPoint {
    /// The state as given.
    #[inline]
    pub fn state(&self) -> &FlightState {
        &self.state
    }
    /// Static air temperature T∞, K.
    #[inline]
    pub fn air_temperature_k(&self) -> f64 {
        self.air_temperature_k
    }
    /// Speed of sound a∞, m/s.
    #[inline]
    pub fn speed_of_sound_m_s(&self) -> f64 {
        self.speed_of_sound_m_s
    }
    /// True airspeed V∞ = M a∞, m/s.
    #[inline]
    pub fn true_airspeed_m_s(&self) -> f64 {
        self.true_airspeed_m_s
    }
    /// sin θ = (dh/dt)/V of Eq. (4).
    #[inline]
    pub fn sin_climb_angle(&self) -> f64 {
        self.sin_climb_angle
    }
    /// Net vertical acceleration g_n, m/s² (depends on `ModelOptions::constant_gravity`).
    #[inline]
    pub fn gravity_m_s2(&self) -> f64 {
        self.gravity_m_s2
    }

    /// The same point at another mass, checked against the type's range (the rest of
    /// the state, and all it resolved, stays valid).
    #[inline]
    pub fn with_mass(&self, aircraft: &Aircraft, mass_kg: f64) -> Result<CheckedPoint, ModelError> {
        check_mass(aircraft, mass_kg)?;
        let mut p = *self;
        p.state.mass_kg = mass_kg;
        Ok(p)
    }
}

/// Checks a mass for a point whose state passed [`check_point`]: in range and possible
/// for the type (the checks of [`CheckedPoint::with_mass`]).
#[inline(always)]
pub fn check_mass(aircraft: &Aircraft, mass_kg: f64) -> Result<(), ModelError> {
    ranges::MASS_KG.check(mass_kg)?;
    aircraft.check_mass(mass_kg)?;
    Ok(())
}

/// The largest |sin θ| of Eq. (4) accepted: climb angles below 30°.
pub const MAX_SIN_CLIMB_ANGLE: f64 = 0.5;

/// Checks a state for the point model: every field in range (`validate_state`), the
/// mass within the type's range, and the climb angle of Eq. (4) below 30°; resolves T,
/// a, V and g_n on the way.
#[inline]
pub fn check_point(
    aircraft: &Aircraft,
    state: &FlightState,
    options: &ModelOptions,
) -> Result<CheckedPoint, ModelError> {
    let t = validated_temperature_k(state)?;
    aircraft.check_mass(state.mass_kg)?;
    checked_with_temperature(state, t, options)
}

/// The last check of [`check_point`] and [`check_point_except_mass`], once the fields
/// passed and T is known: a, V and the climb angle of Eq. (4), then g_n.
#[inline(always)]
fn checked_with_temperature(
    state: &FlightState,
    t: f64,
    options: &ModelOptions,
) -> Result<CheckedPoint, ModelError> {
    checked_but_gravity(state, t).map(|c| c.with_gravity(gravity_for(state, options)))
}

/// [`checked_with_temperature`] but for g_n (which never fails): g_n NaN.
#[inline(always)]
fn checked_but_gravity(state: &FlightState, t: f64) -> Result<CheckedPoint, ModelError> {
    let a = speed_of_sound_m_s(t);
    let v = state.mach * a;
    let sin_climb_angle = state.rate_of_climb_m_s / v;
    if !climb_angle_accepted(sin_climb_angle) {
        return Err(climb_angle_error(state.rate_of_climb_m_s));
    }
    Ok(CheckedPoint {
        state: *state,
        air_temperature_k: t,
        speed_of_sound_m_s: a,
        true_airspeed_m_s: v,
        sin_climb_angle,
        gravity_m_s2: f64::NAN,
    })
}

impl CheckedPoint {
    /// The point with its g_n.
    #[inline(always)]
    fn with_gravity(mut self, gravity_m_s2: f64) -> CheckedPoint {
        self.gravity_m_s2 = gravity_m_s2;
        self
    }
}

/// A flight state that passed every check of [`check_point`] but those of its mass: for
/// a caller that checks a state once and meets its masses later (the whole-flight
/// integration checks and prepares the states of several intervals before it knows
/// their masses). [`Self::at_mass`] makes it a [`CheckedPoint`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckedExceptMass(CheckedPoint);

impl CheckedExceptMass {
    /// The state as given (its mass unchecked).
    #[inline]
    pub fn state(&self) -> &FlightState {
        self.0.state()
    }

    /// The point at `mass_kg`: `check_point` of the state at that mass, with the same
    /// result and the same error (the other fields passed, so only the mass can fail,
    /// and `check_point` checks it first against `ranges::MASS_KG`, then against the
    /// type, as `check_mass` does).
    #[inline]
    pub fn at_mass(&self, aircraft: &Aircraft, mass_kg: f64) -> Result<CheckedPoint, ModelError> {
        self.0.with_mass(aircraft, mass_kg)
    }

    /// The checked point whose mass is not checked: for the lanes of the mass-independent
    /// preparation (`performance::prepare_points`), which do not read the mass.
    #[inline]
    #[cfg(test)]
    pub(crate) fn point_ignoring_mass(&self) -> &CheckedPoint {
        &self.0
    }
}

/// A flight state that passed every check of [`check_point_except_mass`], its net
/// vertical acceleration g_n not yet computed: for a caller that computes g_n of many
/// states at once (`gravity::vertical_acceleration_lanes`; the whole-flight
/// integration's window). [`Self::with_gravity`] with that g_n is
/// `check_point_except_mass` of the state, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CheckedExceptGravity(CheckedPoint);

impl CheckedExceptGravity {
    /// The state as given (its mass unchecked).
    #[inline]
    pub fn state(&self) -> &FlightState {
        self.0.state()
    }

    /// Puts the inputs of the state's g_n into lane `k` (the choice of `gravity_for`:
    /// the constant without a latitude or with `constant_gravity`).
    #[inline(always)]
    pub fn set_gravity_lane<const N: usize>(
        &self,
        lanes: &mut GravityLanes<N>,
        k: usize,
        options: &ModelOptions,
    ) {
        let s = self.state();
        let track = s
            .ground_track
            .map_or((0.0, 0.0), |g| (g.groundspeed_m_s, g.track_deg));
        lanes.latitude_deg[k] = s.latitude_deg.unwrap_or(0.0);
        lanes.flight_level[k] = s.flight_level;
        lanes.groundspeed_m_s[k] = track.0;
        lanes.track_deg[k] = track.1;
        lanes.local[k] = s.latitude_deg.is_some() && !options.constant_gravity;
    }

    /// The checked point whose mass is not checked and whose g_n is NaN: for the
    /// lanes of `performance::prepare_points` before their g_n is written.
    #[inline]
    pub fn point_ignoring_mass_and_gravity(&self) -> &CheckedPoint {
        &self.0
    }

    /// The state checked but for its mass, with its g_n (the lane that
    /// [`Self::set_gravity_lane`] filled).
    #[inline]
    pub fn with_gravity(self, gravity_m_s2: f64) -> CheckedExceptMass {
        CheckedExceptMass(self.0.with_gravity(gravity_m_s2))
    }
}

/// [`check_point_except_mass`] without g_n: `Ok` exactly when it is.
#[inline]
pub(crate) fn check_point_except_mass_and_gravity(
    state: &FlightState,
) -> Result<CheckedExceptGravity, ModelError> {
    let t = validated_temperature_except_mass_k(state)?;
    checked_but_gravity(state, t).map(CheckedExceptGravity)
}

/// The checks of [`check_point`] but those of the mass (range and type): `Ok` exactly
/// when `check_point` of the state at a mass that passes `check_mass` is `Ok`, with the
/// same T, a, V, sin θ and g_n.
#[inline]
pub fn check_point_except_mass(
    state: &FlightState,
    options: &ModelOptions,
) -> Result<CheckedExceptMass, ModelError> {
    let t = validated_temperature_except_mass_k(state)?;
    checked_with_temperature(state, t, options).map(CheckedExceptMass)
}

/// Whether sin θ = (dh/dt)/V of Eq. (4) gives a climb angle below 30° (false for NaN).
#[inline(always)]
pub(crate) fn climb_angle_accepted(sin_climb_angle: f64) -> bool {
    sin_climb_angle.abs() < MAX_SIN_CLIMB_ANGLE
}

#[cold]
pub(crate) fn climb_angle_error(rate_of_climb_m_s: f64) -> ModelError {
    ModelError::InvalidInput {
        field: "rate_of_climb_m_s",
        value: rate_of_climb_m_s,
        allowed: "|rate of climb| below half the true airspeed (climb angle < 30 deg)",
    }
}

/// The net vertical acceleration g_n of Eqs (8)–(9) for a state: the constant
/// (g_SL)_ISA without a latitude or with `constant_gravity`, else the local value.
#[inline]
pub(crate) fn gravity_for(state: &FlightState, options: &ModelOptions) -> f64 {
    match (state.latitude_deg, options.constant_gravity) {
        (Some(lat), false) => {
            let track = state.ground_track.map(|g| (g.groundspeed_m_s, g.track_deg));
            vertical_acceleration_m_s2(lat, state.flight_level, track)
        }
        _ => G_ISA_M_S2,
    }
}
