//! Operating limits, envelope, climb capability, flight idle, LTO and air data through
//! the C ABI: the core's numbers, and a status for every bad input.

use super::common::*;
use crate::*;
use psmodel::atmosphere::{pressure_from_flight_level, Atmosphere};
use psmodel::limits::{check_state, Envelope};
use psmodel::{evaluate, AircraftDatabase, FlightState, LimitFlags, ModelOptions};
use std::ptr::{null, null_mut};

fn a320() -> &'static psmodel::Aircraft {
    AircraftDatabase::embedded().get("A320").unwrap()
}

#[test]
fn check_limits_matches_the_core_and_flags_real_violations() {
    let h = aircraft("A320");
    let o = psm_options_default();
    let cases = [
        (65_000.0, 0.78, 350.0, 0u32),
        (72_000.0, 0.78, 430.0, 0), // above FL_MO = 410: cabin pressure (and more)
        (65_000.0, 0.86, 350.0, 0), // above M_MO = 0.82
        (65_000.0, 0.60, 80.0, 0),  // 250 kt CAS exceeded below FL100
    ];
    let mut seen = LimitFlags::empty();
    for (m, mach, fl, _) in cases {
        for relaxed in [0u32, 1] {
            let s = psm_flight_state_steady(m, mach, fl);
            let mut bits = u32::MAX;
            // SAFETY: valid pointers.
            let st = unsafe { psm_limits_check(h, &s, &o, relaxed, &mut bits) };
            assert_eq!(st, PsmStatus::PsmOk, "{}", message());
            let cs = FlightState::steady(m, mach, fl);
            let p = evaluate(a320(), &cs, &ModelOptions::default()).unwrap();
            let expected = check_state(a320(), &cs, &p, relaxed == 1);
            assert_eq!(bits, expected.bits(), "M{mach} FL{fl} relaxed {relaxed}");
            seen.insert(LimitFlags(bits));
        }
    }
    assert!(seen.contains(LimitFlags::CABIN_PRESSURE), "{seen}");
    assert!(seen.contains(LimitFlags::MAX_MACH), "{seen}");
    assert!(seen.contains(LimitFlags::ATC_250_KT), "{seen}");
    // The cruise point is inside every limit.
    let mut bits = 1;
    // SAFETY: valid pointers.
    unsafe { psm_limits_check(h, &cruise(), &o, 0, &mut bits) };
    assert_eq!(bits, 0);
    // Errors.
    // SAFETY: NULL / bad arguments are what is tested.
    unsafe {
        let st = psm_limits_check(h, &cruise(), &o, 2, &mut bits);
        assert_failed(st, PsmStatus::PsmErrInvalidArgument, &["relaxed = 2"]);
        let st = psm_limits_check(h, &cruise(), &o, 0, null_mut());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["limit_flags is NULL"]);
        let bad = PsmFlightState {
            mach: f64::NAN,
            ..cruise()
        };
        let st = psm_limits_check(h, &bad, &o, 0, &mut bits);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["mach = NaN"]);
        let st = psm_limits_check(null(), &cruise(), &o, 0, &mut bits);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["aircraft is NULL"]);
    }
    free(h);
}

#[test]
fn envelope_matches_the_core() {
    let h = aircraft("A320");
    let mass = 0.9 * a320().mtom_kg;
    for relaxed in [0u32, 1] {
        let mut e = PsmEnvelope::default();
        // SAFETY: valid pointers.
        let st = unsafe { psm_envelope_compute(h, mass, 10.0, relaxed, 0.78, &mut e) };
        assert_eq!(st, PsmStatus::PsmOk, "{}", message());
        let mut c = Envelope::new(a320(), mass, Atmosphere::with_isa_deviation(10.0)).unwrap();
        if relaxed == 1 {
            c = c.relaxed();
        }
        assert_eq!(
            e.manoeuvre_min_pressure_pa,
            c.manoeuvre_min_pressure_pa(0.78)
        );
        assert_eq!(
            e.manoeuvre_max_flight_level,
            c.manoeuvre_max_flight_level(0.78)
        );
        assert_eq!(
            e.aerodynamic_ceiling_flight_level,
            c.aerodynamic_ceiling().flight_level
        );
        assert_eq!(e.aerodynamic_ceiling_mach, c.aerodynamic_ceiling().mach);
        assert_eq!(
            e.aerodynamic_ceiling_approx_flight_level,
            c.aerodynamic_ceiling_approx().flight_level
        );
        assert_eq!(e.has_service_ceiling, 1);
        assert_eq!(
            e.service_ceiling_flight_level,
            c.service_ceiling_flight_level(0.78).unwrap()
        );
        assert_eq!(e.has_service_ceiling_approx, 1);
        assert_eq!(
            e.service_ceiling_approx_flight_level,
            c.service_ceiling_approx_flight_level()
        );
        assert_eq!(e.cabin_pressure_flight_level, 410.0);
        assert_eq!(e.max_eas_m_s, c.max_eas_m_s());
        assert_eq!(e.has_max_speed_min_flight_level, 1);
        assert_eq!(
            e.max_speed_min_flight_level,
            c.max_speed_min_flight_level(0.78).unwrap()
        );
        assert_eq!(e.crossover_mach, 0.82);
        assert_eq!(e.crossover_flight_level, c.crossover().flight_level);
        assert_eq!(e.atc_min_flight_level, c.atc_min_flight_level(0.78));
        assert_eq!(e.design_optimum_mass_kg, 0.8 * a320().mtom_kg);
        assert_eq!(e.design_optimum_mach, 0.753);
        // A 66 t A320 in ISA+10 at M0.78: ceilings in the high 30s to low 40s.
        assert!(
            (340.0..460.0).contains(&e.service_ceiling_flight_level),
            "{e:?}"
        );
        assert!(e.aerodynamic_ceiling_flight_level > e.service_ceiling_flight_level - 50.0);
        assert_eq!(e.reserved, 0);
    }
    // Above M_MO there is no lowest flight level for the speed limit.
    let mut e = PsmEnvelope::default();
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { psm_envelope_compute(h, mass, 0.0, 0, 0.85, &mut e) },
        PsmStatus::PsmOk
    );
    assert_eq!(e.has_max_speed_min_flight_level, 0);
    assert!(e.max_speed_min_flight_level.is_nan());
    // Errors.
    // SAFETY: bad arguments are what is tested.
    unsafe {
        let st = psm_envelope_compute(h, f64::NAN, 0.0, 0, 0.78, &mut e);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["mass_kg = NaN"]);
        let st = psm_envelope_compute(h, mass, 200.0, 0, 0.78, &mut e);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["isa_deviation_k = 200"]);
        let st = psm_envelope_compute(h, mass, 0.0, 0, -0.1, &mut e);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["mach = -0.1"]);
        let st = psm_envelope_compute(h, mass, 0.0, 9, 0.78, &mut e);
        assert_failed(st, PsmStatus::PsmErrInvalidArgument, &["relaxed = 9"]);
        let st = psm_envelope_compute(h, mass, 0.0, 0, 0.78, null_mut());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["envelope is NULL"]);
        let st = psm_envelope_compute(null(), mass, 0.0, 0, 0.78, &mut e);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["aircraft is NULL"]);
    }
    free(h);
}

#[test]
fn climb_capability_matches_the_core() {
    let h = aircraft("A320");
    let (mut thrust, mut climb) = (0.0, 0.0);
    // SAFETY: valid pointers.
    let st = unsafe {
        psm_climb_capability_compute(h, 65_000.0, 0.0, 0, 0.78, 350.0, &mut thrust, &mut climb)
    };
    assert_eq!(st, PsmStatus::PsmOk);
    let e = Envelope::new(a320(), 65_000.0, Atmosphere::ISA).unwrap();
    assert_eq!(thrust, e.max_climb_thrust_n(0.78, 350.0));
    assert_eq!(climb, e.residual_climb_rate_m_s(0.78, 350.0));
    // (C_T)_MCC ≈ 0.0422 at this point (engine test) → 0.0422 · 0.7 · 23842 · 0.78² · 122.4.
    let expected = 0.0422 * 0.7 * 23_842.3 * 0.78 * 0.78 * 122.4;
    assert!(
        (thrust / expected - 1.0).abs() < 0.015,
        "{thrust} vs {expected}"
    );
    // Below its ceiling it still climbs (several m/s at FL350, 65 t).
    assert!(climb > 2.0 && climb < 20.0, "{climb}");
    // SAFETY: bad arguments are what is tested.
    unsafe {
        let st =
            psm_climb_capability_compute(h, 65_000.0, 0.0, 0, 0.78, 700.0, &mut thrust, &mut climb);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["flight_level = 700"]);
        let st =
            psm_climb_capability_compute(h, 65_000.0, 0.0, 0, 0.78, 350.0, null_mut(), &mut climb);
        assert_failed(
            st,
            PsmStatus::PsmErrNullPointer,
            &["max_climb_thrust_n is NULL"],
        );
        let st =
            psm_climb_capability_compute(h, 65_000.0, 0.0, 0, 0.78, 350.0, &mut thrust, null_mut());
        assert_failed(
            st,
            PsmStatus::PsmErrNullPointer,
            &["residual_climb_rate_m_s is NULL"],
        );
    }
    free(h);
}

#[test]
fn flight_idle_and_lto_are_the_tables_values() {
    let h = aircraft("A320");
    let mut ff = 0.0;
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { psm_flight_idle_compute(h, 350.0, &mut ff) },
        PsmStatus::PsmOk
    );
    // Eq. (65) at FL350: 0.22 kg/s × (1 − 0.623 + 0.104125).
    assert!((ff - 0.22 * 0.481125).abs() < 1e-12);
    // SAFETY: bad arguments are what is tested.
    unsafe {
        let st = psm_flight_idle_compute(h, f64::NAN, &mut ff);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["flight_level = NaN"]);
        let st = psm_flight_idle_compute(h, 100.0, null_mut());
        assert_failed(
            st,
            PsmStatus::PsmErrNullPointer,
            &["fuel_flow_kg_s is NULL"],
        );
    }
    let mut lto = PsmLto::default();
    // SAFETY: valid pointers.
    assert_eq!(unsafe { psm_lto_compute(h, &mut lto) }, PsmStatus::PsmOk);
    // Table 1: 2.15 kg/s and 225 kN at take-off; ICAO times 0.7, 2.2, 4.0 min.
    assert_eq!(lto.take_off.fuel_flow_kg_s, 2.15);
    assert_eq!(lto.take_off.thrust_n, 225_000.0);
    assert!((lto.climb_out.fuel_flow_kg_s - 1.763).abs() < 1e-12);
    assert_eq!(lto.climb_out.thrust_fraction, 0.85);
    assert!((lto.approach.fuel_flow_kg_s - 0.602).abs() < 1e-12);
    assert_eq!(
        (
            lto.take_off.time_s,
            lto.climb_out.time_s,
            lto.approach.time_s
        ),
        (42.0, 132.0, 240.0)
    );
    assert!((lto.airborne_fuel_kg - 2.15 * 217.44).abs() < 1e-9);
    let sum = lto.take_off.fuel_kg + lto.climb_out.fuel_kg + lto.approach.fuel_kg;
    assert!((sum - lto.airborne_fuel_kg).abs() < 1e-9);
    // SAFETY: NULL arguments are what is tested.
    unsafe {
        assert_failed(
            psm_lto_compute(h, null_mut()),
            PsmStatus::PsmErrNullPointer,
            &["lto is NULL"],
        );
        assert_failed(
            psm_lto_compute(null(), &mut lto),
            PsmStatus::PsmErrNullPointer,
            &["aircraft is NULL"],
        );
    }
    free(h);
}

#[test]
fn atmosphere_functions_match_icao_values() {
    let mut p = 0.0;
    let mut fl = 0.0;
    let mut t = 0.0;
    // SAFETY: valid pointers.
    unsafe {
        assert_eq!(
            psm_pressure_from_flight_level(360.0, &mut p),
            PsmStatus::PsmOk
        );
        // ICAO Doc 7488 at 36,000 ft: 22 729 Pa (to the paper's 6-digit coefficients).
        assert!((p / 22_729.28 - 1.0).abs() < 1e-4, "{p}");
        assert_eq!(p, pressure_from_flight_level(360.0));
        assert_eq!(psm_flight_level_from_pressure(p, &mut fl), PsmStatus::PsmOk);
        assert!((fl - 360.0).abs() < 1e-9);
        assert_eq!(
            psm_isa_temperature_from_flight_level(100.0, &mut t),
            PsmStatus::PsmOk
        );
        assert!((t - 268.338).abs() < 1e-3);
        let mut air = PsmAirProperties::default();
        assert_eq!(
            psm_air_properties_compute(101_325.0, 288.15, &mut air),
            PsmStatus::PsmOk
        );
        assert!((air.density_kg_m3 - 1.225).abs() < 1e-4);
        assert!((air.speed_of_sound_m_s - 340.294).abs() < 1e-3);
        assert!((air.dynamic_viscosity_pa_s / 1.7894e-5 - 1.0).abs() < 1e-4);
        // Errors name the argument.
        let st = psm_pressure_from_flight_level(f64::INFINITY, &mut p);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["flight_level = inf"]);
        let st = psm_flight_level_from_pressure(-5.0, &mut fl);
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["static_pressure_pa = -5", "Pa"],
        );
        let st = psm_flight_level_from_pressure(200_000.0, &mut fl);
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["static_pressure_pa = 200000"],
        );
        let st = psm_isa_temperature_from_flight_level(0.0, null_mut());
        assert_failed(
            st,
            PsmStatus::PsmErrNullPointer,
            &["air_temperature_k is NULL"],
        );
        let st = psm_air_properties_compute(101_325.0, 20.0, &mut air);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["air_temperature_k = 20"]);
        let st = psm_air_properties_compute(f64::NAN, 250.0, &mut air);
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["static_pressure_pa = NaN"],
        );
    }
}

#[test]
fn airspeed_conversions_round_trip_and_match_standard_values() {
    let p = pressure_from_flight_level(100.0);
    let t = 268.338;
    let mut from_cas = PsmAirspeeds::default();
    // SAFETY: valid pointers.
    unsafe {
        let cas = 250.0 * 1852.0 / 3600.0;
        assert_eq!(
            psm_airspeeds_from_calibrated_airspeed(cas, p, t, &mut from_cas),
            PsmStatus::PsmOk
        );
        // 250 kt CAS at FL100 ISA: M 0.4523, 288.7 kt TAS (standard tables).
        assert!((from_cas.mach - 0.4523).abs() < 3e-4);
        assert!((from_cas.true_airspeed_m_s * 3600.0 / 1852.0 - 288.7).abs() < 0.5);
        assert!((from_cas.calibrated_airspeed_m_s - cas).abs() < 1e-9);
        assert!(from_cas.equivalent_airspeed_m_s < cas);
        // q = 0.7 p M²; p_i > q (compressibility).
        let q = 0.7 * p * from_cas.mach * from_cas.mach;
        assert!((from_cas.dynamic_pressure_pa - q).abs() < 1e-9 * q);
        assert!(from_cas.impact_pressure_pa > q);
        for (name, f) in [
            (
                "mach",
                psm_airspeeds_from_mach
                    as unsafe extern "C" fn(f64, f64, f64, *mut PsmAirspeeds) -> PsmStatus,
            ),
            ("tas", psm_airspeeds_from_true_airspeed),
            ("eas", psm_airspeeds_from_equivalent_airspeed),
        ] {
            let v = match name {
                "mach" => from_cas.mach,
                "tas" => from_cas.true_airspeed_m_s,
                _ => from_cas.equivalent_airspeed_m_s,
            };
            let mut a = PsmAirspeeds::default();
            assert_eq!(f(v, p, t, &mut a), PsmStatus::PsmOk, "{name}");
            assert!((a.mach / from_cas.mach - 1.0).abs() < 1e-12, "{name}");
            assert!(
                (a.calibrated_airspeed_m_s / from_cas.calibrated_airspeed_m_s - 1.0).abs() < 1e-12
            );
        }
        // Errors: supersonic, NaN, NULL.
        let mut a = PsmAirspeeds::default();
        let st = psm_airspeeds_from_true_airspeed(400.0, p, t, &mut a);
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["true_airspeed_m_s = 400", "subsonic"],
        );
        let st = psm_airspeeds_from_mach(1.0, p, t, &mut a);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["mach = 1"]);
        let st = psm_airspeeds_from_calibrated_airspeed(f64::NAN, p, t, &mut a);
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["calibrated_airspeed_m_s = NaN"],
        );
        let st = psm_airspeeds_from_equivalent_airspeed(100.0, p, f64::NAN, &mut a);
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["air_temperature_k = NaN"],
        );
        let st = psm_airspeeds_from_mach(0.5, p, t, null_mut());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["airspeeds is NULL"]);
    }
}

#[test]
fn envelope_names_an_isa_deviation_out_of_range() {
    let mut e = std::mem::MaybeUninit::<crate::limits::PsmEnvelope>::uninit();
    let h = {
        let mut h = std::ptr::null_mut();
        let code = std::ffi::CString::new("A320").unwrap();
        // SAFETY: valid pointers.
        assert_eq!(
            unsafe { crate::aircraft::psm_aircraft_new(code.as_ptr(), &mut h) },
            crate::status::PsmStatus::PsmOk
        );
        h
    };
    // SAFETY: valid handle and output.
    let st =
        unsafe { crate::limits::psm_envelope_compute(h, 65_000.0, -80.0, 0, 0.78, e.as_mut_ptr()) };
    assert_ne!(st, crate::status::PsmStatus::PsmOk);
    // SAFETY: the message is a valid C string.
    let msg = unsafe { std::ffi::CStr::from_ptr(crate::status::psm_last_error_message()) }
        .to_string_lossy()
        .into_owned();
    assert!(
        msg.contains("isa_deviation_k") && msg.contains("-80") && msg.contains("-60 to 60"),
        "{msg}"
    );
    // SAFETY: handle from psm_aircraft_new.
    unsafe { crate::aircraft::psm_aircraft_free(h) };
}
