//! Numbers in error messages, through the C ABI and the CLI: a huge or tiny value is
//! shown in scientific notation (`psmodel::error::MessageValue`), so a message stays
//! short and still names the field.

mod ffi_common;
use ffi_common::*;
use psmodel::ffi::*;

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

#[test]
fn cli_arguments_huge_or_tiny_are_short_in_messages() {
    let cases: [(&[&str], &str); 4] = [
        (
            &["flight", "--initial-mass-kg", "1e300"],
            "--initial-mass-kg = 1e300 is invalid (allowed: 22065 to 110323 kg",
        ),
        (
            &["flight", "--smoothing-s=-2.5e-200"],
            "--smoothing-s = -2.5e-200 is invalid",
        ),
        (
            &["envelope", "--aircraft", "A320", "--mass-kg", "1e300"],
            "--mass-kg = 1e300 is invalid (allowed: 14710 to 110323 kg",
        ),
        (
            &["envelope", "--aircraft", "A320", "--mass-fraction", "3e15"],
            "--mass-fraction = 3e15 is invalid",
        ),
    ];
    for (args, expected) in cases {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_psmodel"))
            .args(args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(err.len() < 300, "{args:?}: {} bytes: {err}", err.len());
    }
}
