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
    let st = unsafe { psm_evaluate(h, &s, &o, &mut r) };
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
