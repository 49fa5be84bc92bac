//! psm_point_evaluate, psm_flight_state_steady and psm_options_default: the C path gives the
//! core's numbers exactly, every input selector works, and every bad input is a status.

use super::common::*;
use crate::*;
use psmodel::air_data::{cas_from_mach_m_s, eas_from_mach_m_s};
use psmodel::atmosphere::{isa_temperature_k, pressure_from_flight_level, speed_of_sound_m_s};
use psmodel::{evaluate, AirTemperature, AircraftDatabase, FlightState, GroundTrack, ModelOptions};
use std::ptr::{null, null_mut};

fn run(h: *const PsmAircraft, s: &PsmFlightState, o: &PsmOptions) -> (PsmStatus, PsmPointResult) {
    let mut r = PsmPointResult::default();
    // SAFETY: valid pointers.
    let status = unsafe { psm_point_evaluate(h, s, o, &mut r) };
    (status, r)
}

fn core(s: &FlightState) -> psmodel::PointResult {
    let a = AircraftDatabase::embedded().get("A320").unwrap();
    evaluate(a, s, &ModelOptions::default()).unwrap()
}

#[test]
fn a320_cruise_matches_the_core_exactly() {
    let h = aircraft("A320");
    let (status, r) = run(h, &cruise(), &psm_options_default());
    assert_eq!(status, PsmStatus::PsmOk);
    let c = core(&FlightState::steady(65_000.0, 0.78, 350.0));
    // The adapter copies; any difference at all would be a bug.
    assert_eq!(r.mach, 0.78);
    assert_eq!(r.static_pressure_pa, c.static_pressure_pa);
    assert_eq!(r.air_temperature_k, c.air_temperature_k);
    assert_eq!(r.density_kg_m3, c.density_kg_m3);
    assert_eq!(r.speed_of_sound_m_s, c.speed_of_sound_m_s);
    assert_eq!(r.dynamic_viscosity_pa_s, c.dynamic_viscosity_pa_s);
    assert_eq!(r.true_airspeed_m_s, c.true_airspeed_m_s);
    assert_eq!(r.gravity_m_s2, c.gravity_m_s2);
    assert_eq!(r.climb_angle_rad, c.climb_angle_rad);
    assert_eq!(r.reynolds_number, c.reynolds_number);
    assert_eq!(
        r.skin_friction_coefficient,
        c.polar.skin_friction_coefficient
    );
    assert_eq!(
        r.zero_lift_drag_coefficient,
        c.polar.zero_lift_drag_coefficient
    );
    assert_eq!(r.oswald_factor, c.polar.oswald_factor);
    assert_eq!(
        r.lift_dependent_drag_factor,
        c.polar.lift_dependent_drag_factor
    );
    assert_eq!(r.crest_critical_mach, c.polar.crest_critical_mach);
    assert_eq!(r.wave_drag_variable, c.polar.wave_drag_variable);
    assert_eq!(r.wave_drag_coefficient, c.polar.wave_drag_coefficient);
    assert_eq!(r.lift_coefficient, c.lift_coefficient);
    assert_eq!(r.drag_coefficient, c.drag_coefficient);
    assert_eq!(r.lift_to_drag, c.lift_to_drag);
    assert_eq!(r.thrust_n, c.thrust_n);
    assert_eq!(r.thrust_coefficient, c.thrust_coefficient);
    assert_eq!(r.best_overall_efficiency, c.efficiency.best_efficiency);
    assert_eq!(
        r.thrust_coefficient_at_best_efficiency,
        c.efficiency.thrust_coefficient_at_best_efficiency
    );
    assert_eq!(r.normalised_thrust, c.efficiency.normalised_thrust);
    assert_eq!(r.map_overall_efficiency, c.efficiency.overall_efficiency);
    assert_eq!(r.overall_efficiency_new, c.overall_efficiency_new);
    assert_eq!(
        r.overall_efficiency_in_service,
        c.overall_efficiency_in_service
    );
    assert_eq!(r.fuel_flow_kg_s, c.fuel_flow_kg_s);
    assert_eq!(r.flight_idle_fuel_flow_kg_s, c.flight_idle_fuel_flow_kg_s);
    assert_eq!(r.flight_idle, u32::from(c.flight_idle));
    assert_eq!(r.model_flags, c.flags.bits());
    assert_eq!(r.iterations, c.iterations);
    // And the numbers are the physical ones: A320 cruise burns 2.2–2.7 t/h at L/D 15–19.
    assert!(
        (2.2..2.7).contains(&(r.fuel_flow_kg_s * 3.6)),
        "{}",
        r.fuel_flow_kg_s
    );
    assert!((15.0..19.0).contains(&r.lift_to_drag));
    // FL350 ISA: 216.65 + 0.0065·(11000 − 10668) K = 218.81 K, 23.84 kPa.
    assert!((r.air_temperature_k - 218.808).abs() < 1e-3);
    assert!((r.static_pressure_pa - 23_842.3).abs() < 1.0);
    free(h);
}

#[test]
fn airspeed_kinds_give_the_same_point_as_mach() {
    let h = aircraft("A320");
    let o = psm_options_default();
    let (_, by_mach) = run(h, &cruise(), &o);
    let t = isa_temperature_k(350.0);
    let p = pressure_from_flight_level(350.0);
    let cases = [
        (PsmSpeedKind::TrueAirspeed, 0.78 * speed_of_sound_m_s(t)),
        (PsmSpeedKind::CalibratedAirspeed, cas_from_mach_m_s(0.78, p)),
        (PsmSpeedKind::EquivalentAirspeed, eas_from_mach_m_s(0.78, p)),
    ];
    for (kind, v) in cases {
        let mut s = cruise();
        s.mach = f64::NAN; // not read
        s.speed_kind = kind as u32;
        match kind {
            PsmSpeedKind::TrueAirspeed => s.true_airspeed_m_s = v,
            PsmSpeedKind::CalibratedAirspeed => s.calibrated_airspeed_m_s = v,
            _ => s.equivalent_airspeed_m_s = v,
        }
        let (status, r) = run(h, &s, &o);
        assert_eq!(status, PsmStatus::PsmOk, "{kind:?}: {}", message());
        // Round trip through Appendix B: exact to a few ulp of Mach.
        assert!((r.mach - 0.78).abs() < 1e-12, "{kind:?}: {}", r.mach);
        assert!((r.fuel_flow_kg_s / by_mach.fuel_flow_kg_s - 1.0).abs() < 1e-11);
    }
    // 250 kt CAS at FL100 is M 0.4523 (standard tables).
    let mut s = psm_flight_state_steady(60_000.0, f64::NAN, 100.0);
    s.speed_kind = PsmSpeedKind::CalibratedAirspeed as u32;
    s.calibrated_airspeed_m_s = 250.0 * 1852.0 / 3600.0;
    let (status, r) = run(h, &s, &o);
    assert_eq!(status, PsmStatus::PsmOk);
    assert!((r.mach - 0.4523).abs() < 3e-4, "{}", r.mach);
    free(h);
}

#[test]
fn temperature_latitude_and_ground_track_reach_the_core() {
    let h = aircraft("A320");
    let o = psm_options_default();
    let mut s = cruise();
    s.temperature_kind = PsmTemperatureKind::IsaDeviation as u32;
    s.isa_deviation_k = 12.0;
    s.air_temperature_k = f64::NAN; // not read
    s.has_latitude = 1;
    s.latitude_deg = 47.0;
    s.has_ground_track = 1;
    s.groundspeed_m_s = 240.0;
    s.track_deg = 80.0;
    s.rate_of_climb_m_s = 2.0;
    s.true_airspeed_rate_m_s2 = 0.1;
    s.tailwind_m_s = -20.0;
    s.tailwind_rate_m_s2 = 0.02;
    let (status, r) = run(h, &s, &o);
    assert_eq!(status, PsmStatus::PsmOk, "{}", message());
    let mut cs = FlightState::steady(65_000.0, 0.78, 350.0);
    cs.temperature = AirTemperature::IsaDeviation(12.0);
    cs.latitude_deg = Some(47.0);
    cs.ground_track = Some(GroundTrack {
        groundspeed_m_s: 240.0,
        track_deg: 80.0,
    });
    cs.rate_of_climb_m_s = 2.0;
    cs.true_airspeed_rate_m_s2 = 0.1;
    cs.tailwind_m_s = -20.0;
    cs.tailwind_rate_m_s2 = 0.02;
    let c = core(&cs);
    assert_eq!(r.fuel_flow_kg_s, c.fuel_flow_kg_s);
    assert_eq!(r.gravity_m_s2, c.gravity_m_s2);
    assert_eq!(r.air_temperature_k, isa_temperature_k(350.0) + 12.0);
    // By hand: g(47°) = 9.8078 at sea level, × (1 − 2h/r) at 10.7 km → 9.7749; Eötvös
    // 2ωV sin β cos φ = 0.0235 and V²/r = 0.0090 for 240 m/s eastward → 9.7424.
    assert!((r.gravity_m_s2 - 9.7424).abs() < 1e-3, "{}", r.gravity_m_s2);

    let mut s = cruise();
    s.temperature_kind = PsmTemperatureKind::StaticAirTemperature as u32;
    s.air_temperature_k = 230.0;
    let (status, r) = run(h, &s, &o);
    assert_eq!(status, PsmStatus::PsmOk);
    assert_eq!(r.air_temperature_k, 230.0);
    free(h);
}

#[test]
fn options_reach_the_core() {
    let h = aircraft("A320");
    let d = psm_options_default();
    let core_default = ModelOptions::default();
    assert_eq!(d.deterioration_factor, core_default.deterioration_factor);
    assert_eq!(
        d.lower_calorific_value_j_kg,
        core_default.lower_calorific_value_j_kg
    );
    assert_eq!(d.flight_idle_floor, 1);
    assert_eq!(d.constant_gravity, 0);
    let (_, base) = run(h, &cruise(), &d);
    let fresh = PsmOptions {
        deterioration_factor: 1.0,
        ..d
    };
    let (status, r) = run(h, &cruise(), &fresh);
    assert_eq!(status, PsmStatus::PsmOk);
    // Eq. (66): fuel flow scales with 1/deterioration (the mass-loss term changes it by
    // ~0.3 % of 2.5 %, so 1e-4 relative).
    assert!((base.fuel_flow_kg_s / r.fuel_flow_kg_s - 1.0 / 0.975).abs() < 1e-4);
    // Constant gravity overrides the latitude.
    let mut s = cruise();
    s.has_latitude = 1;
    s.latitude_deg = 0.0;
    let constant = PsmOptions {
        constant_gravity: 1,
        ..d
    };
    let (_, r) = run(h, &s, &constant);
    assert_eq!(r.gravity_m_s2, 9.80665);
    // Flight-idle floor off: a descent with a little positive thrust keeps the Eq. (19)
    // fuel flow, which is below flight idle there (60 t, M0.5, FL380, −10 m/s).
    let mut s = psm_flight_state_steady(60_000.0, 0.5, 380.0);
    s.rate_of_climb_m_s = -10.0;
    let (_, on) = run(h, &s, &d);
    let off = PsmOptions {
        flight_idle_floor: 0,
        ..d
    };
    let (_, r) = run(h, &s, &off);
    assert_eq!(on.flight_idle, 1);
    assert_eq!(r.flight_idle, 0);
    assert!(r.thrust_n > 0.0);
    assert!(r.fuel_flow_kg_s < on.fuel_flow_kg_s);
    assert_eq!(on.fuel_flow_kg_s, on.flight_idle_fuel_flow_kg_s);
    free(h);
}

#[test]
fn steady_state_helper_fills_every_field() {
    let s = psm_flight_state_steady(1.0, 2.0, 3.0);
    assert_eq!((s.mass_kg, s.mach, s.flight_level), (1.0, 2.0, 3.0));
    assert_eq!(s.speed_kind, PsmSpeedKind::Mach as u32);
    assert_eq!(s.temperature_kind, PsmTemperatureKind::Isa as u32);
    assert_eq!((s.has_latitude, s.has_ground_track), (0, 0));
    assert_eq!(
        s.rate_of_climb_m_s + s.tailwind_m_s + s.tailwind_rate_m_s2,
        0.0
    );
    assert_eq!(s.true_airspeed_rate_m_s2, 0.0);
}

#[test]
fn null_pointers_are_reported_by_name() {
    let h = aircraft("A320");
    let s = cruise();
    let o = psm_options_default();
    let mut r = PsmPointResult::default();
    // SAFETY: NULL is what is being tested; the others are valid.
    unsafe {
        let st = psm_point_evaluate(null(), &s, &o, &mut r);
        assert_failed(
            st,
            PsmStatus::PsmErrNullPointer,
            &["psm_point_evaluate", "aircraft is NULL"],
        );
        let st = psm_point_evaluate(h, null(), &o, &mut r);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["state is NULL"]);
        let st = psm_point_evaluate(h, &s, null(), &mut r);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["options is NULL"]);
        let st = psm_point_evaluate(h, &s, &o, null_mut());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["result is NULL"]);
    }
    free(h);
}

#[test]
fn bad_values_are_out_of_range_and_leave_the_result_untouched() {
    let h = aircraft("A320");
    let o = psm_options_default();
    let sentinel = PsmPointResult {
        fuel_flow_kg_s: -123.0,
        iterations: 777,
        ..PsmPointResult::default()
    };
    let cases: Vec<(&str, PsmFlightState, &[&str])> = vec![
        (
            "NaN mass",
            PsmFlightState {
                mass_kg: f64::NAN,
                ..cruise()
            },
            &["mass_kg = NaN", "allowed"],
        ),
        (
            "negative mass",
            PsmFlightState {
                mass_kg: -5.0,
                ..cruise()
            },
            &["mass_kg = -5"],
        ),
        (
            "infinite Mach",
            PsmFlightState {
                mach: f64::INFINITY,
                ..cruise()
            },
            &["mach = inf"],
        ),
        (
            "Mach 1.2",
            PsmFlightState {
                mach: 1.2,
                ..cruise()
            },
            &["mach = 1.2"],
        ),
        (
            "FL 900",
            PsmFlightState {
                flight_level: 900.0,
                ..cruise()
            },
            &["flight_level = 900", "-20 to 650"],
        ),
        (
            "rate of climb NaN",
            PsmFlightState {
                rate_of_climb_m_s: f64::NAN,
                ..cruise()
            },
            &["rate_of_climb_m_s"],
        ),
        (
            "ISA deviation 100",
            PsmFlightState {
                temperature_kind: PsmTemperatureKind::IsaDeviation as u32,
                isa_deviation_k: 100.0,
                ..cruise()
            },
            &["isa_deviation_k = 100"],
        ),
        (
            "latitude 95",
            PsmFlightState {
                has_latitude: 1,
                latitude_deg: 95.0,
                ..cruise()
            },
            &["latitude_deg = 95"],
        ),
        (
            "negative TAS",
            PsmFlightState {
                speed_kind: PsmSpeedKind::TrueAirspeed as u32,
                true_airspeed_m_s: -1.0,
                ..cruise()
            },
            &["true_airspeed_m_s = -1"],
        ),
        (
            "supersonic TAS",
            PsmFlightState {
                speed_kind: PsmSpeedKind::TrueAirspeed as u32,
                true_airspeed_m_s: 400.0,
                ..cruise()
            },
            &["true_airspeed_m_s = 400", "Mach number (1.34"],
        ),
        (
            "TAS with a bad flight level names the flight level",
            PsmFlightState {
                speed_kind: PsmSpeedKind::TrueAirspeed as u32,
                true_airspeed_m_s: 230.0,
                flight_level: f64::NAN,
                ..cruise()
            },
            &["flight_level = NaN"],
        ),
    ];
    for (what, s, parts) in cases {
        let mut r = sentinel;
        // SAFETY: valid pointers.
        let st = unsafe { psm_point_evaluate(h, &s, &o, &mut r) };
        assert_eq!(st, PsmStatus::PsmErrOutOfRange, "{what}: {}", message());
        for p in parts {
            assert!(message().contains(p), "{what}: {:?} lacks {p:?}", message());
        }
        assert_eq!(r, sentinel, "{what}: result written on failure");
    }
    // A bad option value is out of range too.
    let bad = PsmOptions {
        deterioration_factor: 2.0,
        ..o
    };
    let (st, _) = run(h, &cruise(), &bad);
    assert_failed(
        st,
        PsmStatus::PsmErrOutOfRange,
        &["deterioration_factor = 2"],
    );
    free(h);
}

#[test]
fn malformed_selectors_and_flags_are_invalid_arguments() {
    let h = aircraft("A320");
    let o = psm_options_default();
    let cases: Vec<(PsmFlightState, &str)> = vec![
        (
            PsmFlightState {
                speed_kind: 7,
                ..cruise()
            },
            "state.speed_kind = 7",
        ),
        (
            PsmFlightState {
                temperature_kind: 3,
                ..cruise()
            },
            "state.temperature_kind = 3",
        ),
        (
            PsmFlightState {
                has_latitude: 2,
                ..cruise()
            },
            "state.has_latitude = 2",
        ),
        (
            PsmFlightState {
                has_ground_track: 9,
                ..cruise()
            },
            "state.has_ground_track = 9",
        ),
        (
            PsmFlightState {
                has_ground_track: 1,
                ..cruise()
            },
            "needs has_latitude = 1",
        ),
    ];
    for (s, part) in cases {
        let (st, _) = run(h, &s, &o);
        assert_failed(st, PsmStatus::PsmErrInvalidArgument, &[part]);
    }
    let bad = PsmOptions {
        flight_idle_floor: 2,
        ..o
    };
    let (st, _) = run(h, &cruise(), &bad);
    assert_failed(
        st,
        PsmStatus::PsmErrInvalidArgument,
        &["options.flight_idle_floor = 2"],
    );
    let bad = PsmOptions {
        constant_gravity: 5,
        ..o
    };
    let (st, _) = run(h, &cruise(), &bad);
    assert_failed(
        st,
        PsmStatus::PsmErrInvalidArgument,
        &["options.constant_gravity = 5"],
    );
    // A misaligned state pointer is refused before it is read.
    let buf = [0u64; 32];
    let misaligned = (buf.as_ptr() as *const u8).wrapping_add(1) as *const PsmFlightState;
    let mut r = PsmPointResult::default();
    // SAFETY: the pointer is checked and never dereferenced.
    let st = unsafe { psm_point_evaluate(h, misaligned, &o, &mut r) };
    assert_failed(
        st,
        PsmStatus::PsmErrInvalidArgument,
        &["state is not aligned"],
    );
    free(h);
}

#[test]
fn one_handle_is_shared_by_threads() {
    struct Shared(*mut PsmAircraft);
    // SAFETY: PsmAircraft is immutable and documented as thread-safe.
    unsafe impl Send for Shared {}
    unsafe impl Sync for Shared {}
    impl Shared {
        fn get(&self) -> *const PsmAircraft {
            self.0
        }
    }
    let h = Shared(aircraft("B738"));
    let o = psm_options_default();
    let reference: Vec<f64> = (0..200)
        .map(|i| {
            let s = psm_flight_state_steady(60_000.0 + 50.0 * i as f64, 0.7, 300.0);
            run(h.0, &s, &o).1.fuel_flow_kg_s
        })
        .collect();
    std::thread::scope(|scope| {
        for _ in 0..4 {
            scope.spawn(|| {
                for (i, expected) in reference.iter().enumerate() {
                    let s = psm_flight_state_steady(60_000.0 + 50.0 * i as f64, 0.7, 300.0);
                    let (st, r) = run(h.get(), &s, &o);
                    assert_eq!(st, PsmStatus::PsmOk);
                    assert_eq!(r.fuel_flow_kg_s, *expected);
                }
            });
        }
    });
    free(h.0);
}
