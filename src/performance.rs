//! One flight point: required thrust, L/D, engine efficiency and fuel flow
//! (Sections 2, 6 and 7; Eqs 4, 7–9, 13, 16–19, 65, 66).
//!
//! This is the hot path: it allocates nothing and returns every intermediate quantity
//! in a plain struct.

use crate::aerodynamics::DragPolar;
use crate::aircraft::Aircraft;
use crate::atmosphere::{
    geometric_from_geopotential_m, isa_temperature_k, pressure_altitude_m, speed_of_sound_m_s,
};
use crate::constants::*;
use crate::engine::Efficiency;
use crate::error::{check_positive, check_range, ModelError};
use crate::flags::ModelFlags;
use crate::gravity::{earth_radius_m, gravity_m_s2, net_gravity_m_s2};
use crate::lanes::{evaluate_lanes, PointLanes, StateLanes};
use serde::{Deserialize, Serialize};

/// Lowest flight level of the clean configuration (Section 5.1, Appendix D: FL 30).
pub const CLEAN_CONFIGURATION_MIN_FL: f64 = 30.0;
/// Low-speed maximum usable lift ratio (C_L)_mu/(C_L)_DO, Eq. (D5).
pub const LOW_SPEED_MAX_LIFT_RATIO: f64 = 1.8;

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
        check_range(
            "deterioration_factor",
            self.deterioration_factor,
            0.5,
            1.0,
            "0.5 to 1",
        )?;
        check_range(
            "lower_calorific_value_j_kg",
            self.lower_calorific_value_j_kg,
            3.0e7,
            1.5e8,
            "3e7 to 1.5e8 J/kg",
        )?;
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
    pub overall_efficiency: f64,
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

/// Checks one flight state; every error names the field, the value and the range.
pub fn validate_state(state: &FlightState) -> Result<(), ModelError> {
    check_positive("mass_kg", state.mass_kg, 2.0e6, "0 < mass_kg <= 2e6")?;
    // Below Mach 0.001 (0.34 m/s) the aircraft is standing still and M² heads for
    // underflow (C_L = inf, NaN fuel flow): an input error, not a flagged point.
    check_range("mach", state.mach, 1e-3, 0.99, "0.001 to 0.99")?;
    check_range(
        "flight_level",
        state.flight_level,
        -20.0,
        650.0,
        "-20 to 650",
    )?;
    match state.temperature {
        AirTemperature::Isa => {}
        AirTemperature::IsaDeviation(d) => {
            check_range("isa_deviation_k", d, -80.0, 80.0, "-80 to 80 K")?;
        }
        AirTemperature::Kelvin(t) => {
            check_range("air_temperature_k", t, 150.0, 350.0, "150 to 350 K")?;
        }
    }
    let t = state.temperature.at_flight_level(state.flight_level);
    check_range("air_temperature_k", t, 150.0, 350.0, "150 to 350 K")?;
    check_range(
        "rate_of_climb_m_s",
        state.rate_of_climb_m_s,
        -150.0,
        150.0,
        "-150 to 150 m/s",
    )?;
    check_range(
        "true_airspeed_rate_m_s2",
        state.true_airspeed_rate_m_s2,
        -30.0,
        30.0,
        "-30 to 30 m/s2",
    )?;
    check_range(
        "tailwind_m_s",
        state.tailwind_m_s,
        -250.0,
        250.0,
        "-250 to 250 m/s",
    )?;
    check_range(
        "tailwind_rate_m_s2",
        state.tailwind_rate_m_s2,
        -30.0,
        30.0,
        "-30 to 30 m/s2",
    )?;
    if let Some(lat) = state.latitude_deg {
        check_range("latitude_deg", lat, -90.0, 90.0, "-90 to 90 deg")?;
    }
    if let Some(g) = state.ground_track {
        check_range(
            "groundspeed_m_s",
            g.groundspeed_m_s,
            0.0,
            600.0,
            "0 to 600 m/s",
        )?;
        check_range("track_deg", g.track_deg, -360.0, 720.0, "-360 to 720 deg")?;
    }
    Ok(())
}

/// Checks a state for the point model: every field in range (`validate_state`), the
/// mass within the type's range, and the climb angle of Eq. (4) below 30°.
pub fn check_point(aircraft: &Aircraft, state: &FlightState) -> Result<(), ModelError> {
    validate_state(state)?;
    aircraft.check_mass(state.mass_kg)?;
    let v = state.mach * speed_of_sound_m_s(state.temperature.at_flight_level(state.flight_level));
    if (state.rate_of_climb_m_s / v).abs() >= 0.5 {
        return Err(ModelError::InvalidInput {
            field: "rate_of_climb_m_s",
            value: state.rate_of_climb_m_s,
            allowed: "|rate of climb| below half the true airspeed (climb angle < 30 deg)",
        });
    }
    Ok(())
}

/// The net vertical acceleration g_n of Eqs (8)–(9): the constant (g_SL)_ISA, or the
/// local g at the latitude and height (A2–A5) with the Eötvös term (Eq. 7).
#[inline]
pub fn vertical_acceleration_m_s2(state: &FlightState, options: &ModelOptions) -> f64 {
    match (state.latitude_deg, options.constant_gravity) {
        (Some(lat), false) => {
            let fl = state.flight_level;
            let h = geometric_from_geopotential_m(pressure_altitude_m(fl), earth_radius_m(lat));
            let g = gravity_m_s2(lat, h);
            match state.ground_track {
                Some(gt) => net_gravity_m_s2(g, lat, h, gt.groundspeed_m_s, gt.track_deg),
                None => g,
            }
        }
        _ => G_ISA_M_S2,
    }
}

/// Evaluates one flight point (Section 6 scheme, Section 7 flight idle).
///
/// The equations are in `lanes::evaluate_lanes`, shared with the batch paths; this runs
/// them for one point after checking it.
pub fn evaluate(
    aircraft: &Aircraft,
    state: &FlightState,
    options: &ModelOptions,
) -> Result<PointResult, ModelError> {
    options.validate()?;
    check_point(aircraft, state)?;
    let mut lanes = StateLanes::<1>::zeroed();
    lanes.set(0, state, options);
    let mut out = PointLanes::<1>::zeroed();
    evaluate_lanes(aircraft, options, &lanes, &mut out);
    Ok(out.result(0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;
    use crate::flight_idle::flight_idle_fuel_flow_kg_s;

    fn a320() -> &'static Aircraft {
        AircraftDatabase::embedded().get("A320").unwrap()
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
        assert!((r.overall_efficiency_in_service / r.overall_efficiency - 0.975).abs() < 1e-12);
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
                Err(ModelError::InvalidInput { field: f, .. }) => assert_eq!(f, field),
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
