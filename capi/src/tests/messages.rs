//! Numbers in error messages through the C ABI: a huge or tiny value is
//! shown in scientific notation (`psmodel::error::MessageValue`), so a message stays
//! short and still names the field.

use super::common::*;
use crate::*;

#[test]
fn a_huge_mass_gives_a_short_message_naming_the_field() {
    let h = aircraft("A320");
    let o = psm_options_default();
    let s = PsmFlightState {
        mass_kg: 1e300,
        ..cruise()
    };
    let mut r = PsmPointResult::default();
    // SAFETY: valid handle, state, options and result.
    let st = unsafe { psm_point_evaluate(h, &s, &o, &mut r) };
    assert_failed(
        st,
        PsmStatus::PsmErrOutOfRange,
        &["mass_kg = 1e300 is invalid"],
    );
    let m = message();
    assert!(m.len() < 120, "{} bytes: {m}", m.len());
    assert!(!m.contains("0000000000"), "{m}");
    free(h);
}

#[test]
fn huge_and_tiny_values_checked_by_the_c_abi_are_short_too() {
    let mut fl = -1.0;
    // SAFETY: valid output pointer.
    let st = unsafe { psm_flight_level_from_pressure(1e300, &mut fl) };
    assert_failed(
        st,
        PsmStatus::PsmErrOutOfRange,
        &["psm_flight_level_from_pressure: static_pressure_pa = 1e300 is invalid"],
    );
    // SAFETY: valid output pointer.
    let st = unsafe { psm_flight_level_from_pressure(2.5e-300, &mut fl) };
    assert_failed(
        st,
        PsmStatus::PsmErrOutOfRange,
        &["static_pressure_pa = 2.5e-300 is"],
    );
    assert!(message().len() < 200, "{}", message());
    assert_eq!(fl, -1.0, "output untouched");
    // An ordinary value is shown as before, in full.
    // SAFETY: valid output pointer.
    let st = unsafe { psm_flight_level_from_pressure(123456.5, &mut fl) };
    assert_failed(
        st,
        PsmStatus::PsmErrOutOfRange,
        &["static_pressure_pa = 123456.5 is"],
    );
}

#[test]
fn a_mass_outside_the_types_range_names_the_type_its_mtom_and_the_range_in_kg() {
    // Issue 11: "mass_kg = 19999.999999999996 is invalid (allowed: 0.2 to 1.5 times the
    // type's MTOM)" left the caller to look up the MTOM. The bounds are shown in whole
    // kg, rounded inwards, so that every mass in the range shown is accepted.
    let core = psmodel::AircraftDatabase::embedded().get("A320").unwrap();
    let (min, max) = ((0.2 * core.mtom_kg).ceil(), (1.5 * core.mtom_kg).floor());
    let mtom = core.mtom_kg.round();
    let expected = format!(
        "mass_kg = 12345.678 is invalid (allowed for the A320: {min} to {max} kg, \
         0.2 to 1.5 times its MTOM of {mtom} kg)"
    );
    let h = aircraft("A320");
    let o = psm_options_default();
    for mass_kg in [12_345.678, 1.6 * core.mtom_kg] {
        let s = PsmFlightState {
            mass_kg,
            ..cruise()
        };
        let mut r = PsmPointResult::default();
        // SAFETY: valid handle, state, options and result.
        let st = unsafe { psm_point_evaluate(h, &s, &o, &mut r) };
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["A320", "kg", &format!("{mtom} kg")],
        );
        if mass_kg < 2e4 {
            assert_eq!(message(), format!("psm_point_evaluate: {expected}"));
        }
    }
    // The range shown is inside the accepted one (an A320: MTOM 73.5–78 t).
    assert!(min >= 0.2 * core.mtom_kg && max <= 1.5 * core.mtom_kg);
    assert!((14_000.0..16_000.0).contains(&min) && (105_000.0..120_000.0).contains(&max));
    for mass_kg in [min, max] {
        let s = PsmFlightState {
            mass_kg,
            ..cruise()
        };
        let mut r = PsmPointResult::default();
        // SAFETY: as above.
        assert_eq!(
            unsafe { psm_point_evaluate(h, &s, &o, &mut r) },
            PsmStatus::PsmOk,
            "{mass_kg}"
        );
    }
    free(h);
}

#[test]
fn a_mach_number_is_checked_against_the_mach_range_and_a_speed_in_m_s() {
    let (p, t) = (23_842.0, 218.8);
    let mut a = PsmAirspeeds::default();
    for mach in [-5e-324, 0.0, 1.0, 3.0, f64::NAN] {
        // SAFETY: valid output pointer.
        let st = unsafe { psm_airspeeds_from_mach(mach, p, t, &mut a) };
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["is invalid (allowed: 0 < mach < 1 (the relations of Appendix B hold"],
        );
        assert!(!message().contains("m/s"), "{}", message());
    }
    // SAFETY: valid output pointer.
    let st = unsafe { psm_airspeeds_from_true_airspeed(-5e-324, p, t, &mut a) };
    assert_failed(
        st,
        PsmStatus::PsmErrOutOfRange,
        &["true_airspeed_m_s = -5e-324 is invalid (allowed: 0 < speed <= 1000 m/s)"],
    );
}

#[test]
fn an_empty_aircraft_code_says_it_is_empty() {
    let mut h = std::ptr::null_mut();
    // SAFETY: valid strings and output pointer.
    let st = unsafe { psm_aircraft_new(c("").as_ptr(), &mut h) };
    assert_failed(
        st,
        PsmStatus::PsmErrUnknownAircraft,
        &["the aircraft type code is empty"],
    );
    assert!(!message().contains("did you mean"), "{}", message());
}
