//! Aircraft handles and the embedded database through the C ABI; status strings, the
//! last-error message, the panic boundary and the version.

use super::common::*;
use crate::*;
use psmodel::AircraftDatabase;
use std::ffi::c_char;
use std::ptr::{null, null_mut};

#[test]
fn database_count_and_codes_match_the_core() {
    let db = AircraftDatabase::embedded();
    assert_eq!(psm_database_count(), 67);
    for (i, a) in db.iter().enumerate() {
        let mut code: *const c_char = null();
        // SAFETY: valid out pointer.
        assert_eq!(unsafe { psm_database_code(i, &mut code) }, PsmStatus::PsmOk);
        assert_eq!(text(code), a.icao());
    }
    let mut code: *const c_char = null();
    // SAFETY: valid out pointer.
    let st = unsafe { psm_database_code(67, &mut code) };
    assert_failed(
        st,
        PsmStatus::PsmErrInvalidArgument,
        &["index = 67", "0 to 66"],
    );
    assert!(code.is_null(), "written on failure");
    // SAFETY: NULL out pointer is what is tested.
    let st = unsafe { psm_database_code(0, null_mut()) };
    assert_failed(st, PsmStatus::PsmErrNullPointer, &["code is NULL"]);
}

#[test]
fn handles_are_created_looked_up_and_freed() {
    let h = aircraft("a320"); // case-insensitive
    let mut code: *const c_char = null();
    // SAFETY: live handle, valid out pointer.
    assert_eq!(unsafe { psm_aircraft_code(h, &mut code) }, PsmStatus::PsmOk);
    assert_eq!(text(code), "A320");
    let mut info = PsmAircraftInfo::default();
    // SAFETY: live handle, valid out pointer.
    assert_eq!(unsafe { psm_aircraft_info(h, &mut info) }, PsmStatus::PsmOk);
    let a = AircraftDatabase::embedded().get("A320").unwrap();
    let r = &a.record;
    assert_eq!(info.first_flight_year, 1987);
    assert_eq!(info.winglets, 0);
    assert_eq!(info.wing_area_m2, 122.4);
    assert_eq!(info.max_takeoff_thrust_kn, r.max_takeoff_thrust_kn);
    assert_eq!(info.psi_0, r.psi_0);
    assert_eq!(info.m_mo, 0.82);
    assert_eq!(info.fl_mo, 410.0);
    assert_eq!(info.mtom_kg, a.mtom_kg);
    // Eq. (49) for the A320: MTOM ≈ 73.5 t; Eq. (63): 0.57 (0.82 + 0.1) a_SL = 178.4 m/s.
    assert!((info.mtom_kg - 73_547.0).abs() < 20.0);
    assert!((info.max_operating_eas_m_s - 0.57 * 0.92 * 340.294).abs() < 1e-2);
    assert!((info.aspect_ratio - 34.10 * 34.10 / 122.4).abs() < 1e-12);
    free(h);
    // Freeing NULL is a no-op.
    free(null_mut());
    // Winglets are reported.
    let h = aircraft("A20N");
    // SAFETY: live handle, valid out pointer.
    assert_eq!(unsafe { psm_aircraft_info(h, &mut info) }, PsmStatus::PsmOk);
    assert_eq!(info.winglets, 1);
    free(h);
}

#[test]
fn bad_codes_and_arguments_are_statuses() {
    let mut h: *mut PsmAircraft = null_mut();
    let code = c("A32O");
    // SAFETY: valid pointers.
    let st = unsafe { psm_aircraft_new(code.as_ptr(), &mut h) };
    assert_failed(
        st,
        PsmStatus::PsmErrUnknownAircraft,
        &["psm_aircraft_new", "A32O", "did you mean", "A320"],
    );
    assert!(h.is_null(), "written on failure");
    // SAFETY: NULL arguments are what is tested.
    unsafe {
        let st = psm_aircraft_new(null(), &mut h);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["code is NULL"]);
        let code = c("A320");
        let st = psm_aircraft_new(code.as_ptr(), null_mut());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["aircraft is NULL"]);
        let bytes = [0xffu8, 0xfe, 0];
        let st = psm_aircraft_new(bytes.as_ptr().cast(), &mut h);
        assert_failed(
            st,
            PsmStatus::PsmErrInvalidArgument,
            &["code is not valid UTF-8"],
        );
        let mut code_out: *const c_char = null();
        let st = psm_aircraft_code(null(), &mut code_out);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["aircraft is NULL"]);
        let st = psm_aircraft_info(null(), &mut PsmAircraftInfo::default());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["aircraft is NULL"]);
    }
}

fn temp_file(name: &str, content: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("psm_ffi_test_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, content).unwrap();
    path
}

fn from_csv(path: &str, code: &str) -> (PsmStatus, *mut PsmAircraft) {
    let mut h: *mut PsmAircraft = null_mut();
    let (p, c) = (c(path), c(code));
    // SAFETY: valid pointers.
    let st = unsafe { psm_aircraft_from_csv(p.as_ptr(), c.as_ptr(), &mut h) };
    (st, h)
}

#[test]
fn user_csv_files_load_and_bad_ones_are_reported() {
    let header = psmodel::aircraft::COLUMNS.join(",");
    let row = "A320,1987,27,5.6,225,2.15,0.22,0.701,5.59,0.309,0.358,0.0347,1529,122.4,34.10,\
               3.95,25.0,8.40,0.656,0.753,5.59E+07,0.590,0.750,0.073,0.869,410,0.82,0";
    let good = temp_file(
        "good.csv",
        &format!("{header}\n{}\n", row.replace("A320", "XA32")),
    );
    let (st, h) = from_csv(good.to_str().unwrap(), "XA32");
    assert_eq!(st, PsmStatus::PsmOk, "{}", message());
    // Same numbers as the embedded A320 row, so the same point.
    let o = psm_options_default();
    let embedded = aircraft("A320");
    let (mut r1, mut r2) = (PsmPointResult::default(), PsmPointResult::default());
    // SAFETY: live handles, valid pointers.
    unsafe {
        assert_eq!(
            psm_point_evaluate(h, &cruise(), &o, &mut r1),
            PsmStatus::PsmOk
        );
        assert_eq!(
            psm_point_evaluate(embedded, &cruise(), &o, &mut r2),
            PsmStatus::PsmOk
        );
    }
    assert_eq!(r1.fuel_flow_kg_s, r2.fuel_flow_kg_s);
    free(h);
    free(embedded);

    let (st, h) = from_csv(good.to_str().unwrap(), "B738");
    assert_failed(st, PsmStatus::PsmErrUnknownAircraft, &["B738"]);
    assert!(h.is_null());
    let (st, _) = from_csv("/nonexistent/dir/aircraft.csv", "A320");
    assert_failed(st, PsmStatus::PsmErrIo, &["/nonexistent/dir/aircraft.csv"]);
    let bad = temp_file(
        "bad.csv",
        &format!("{header}\n{}\n", row.replace(",8.40,", ",eight,")),
    );
    let (st, _) = from_csv(bad.to_str().unwrap(), "A320");
    assert_failed(st, PsmStatus::PsmErrBadData, &["row 1", "psi_0", "eight"]);
    let impossible = temp_file(
        "impossible.csv",
        &format!("{header}\n{}\n", row.replace(",122.4,", ",-122.4,")),
    );
    let (st, _) = from_csv(impossible.to_str().unwrap(), "A320");
    assert_failed(st, PsmStatus::PsmErrBadData, &["wing_area_m2", "-122.4"]);
    let missing = temp_file("missing.csv", "icao,first_flight_year\nA320,1987\n");
    let (st, _) = from_csv(missing.to_str().unwrap(), "A320");
    assert_failed(
        st,
        PsmStatus::PsmErrBadData,
        &["missing.csv': the header has no column 'nominal_opr'"],
    );
    // SAFETY: NULL path is what is tested.
    let st = unsafe { psm_aircraft_from_csv(null(), c("A320").as_ptr(), &mut null_mut()) };
    assert_failed(st, PsmStatus::PsmErrNullPointer, &["path is NULL"]);
}

#[test]
fn status_strings_cover_every_code() {
    for s in PsmStatus::ALL {
        let t = text(psm_status_string(s as u32));
        assert_eq!(t, s.description().to_str().unwrap());
        assert!(!t.is_empty());
    }
    assert_eq!(text(psm_status_string(0)), "success");
    assert_eq!(text(psm_status_string(99)), "internal error in libpsmodel");
    assert_eq!(text(psm_status_string(12345)), "unknown status");
    // The numbers are the ABI: they must never change.
    let numbers: Vec<u32> = PsmStatus::ALL.iter().map(|s| *s as u32).collect();
    assert_eq!(numbers, [0, 1, 2, 3, 4, 5, 6, 7, 8, 99]);
}

#[test]
fn last_error_is_per_thread_and_kept_across_successes() {
    let mut h: *mut PsmAircraft = null_mut();
    let bad = c("NOPE");
    // SAFETY: valid pointers.
    unsafe { psm_aircraft_new(bad.as_ptr(), &mut h) };
    let before = message();
    assert!(
        before.starts_with("psm_aircraft_new: unknown aircraft type 'NOPE'"),
        "{before}"
    );
    let pointer = psm_last_error_message();
    // A successful call leaves it unchanged; the pointer stays the same.
    free(aircraft("A320"));
    assert_eq!(message(), before);
    assert_eq!(psm_last_error_message(), pointer);
    // Another thread has its own (empty) message.
    let other = std::thread::spawn(message).join().unwrap();
    assert_eq!(other, "");
}

#[test]
fn long_messages_are_truncated_safely() {
    let long = "é".repeat(2000);
    crate::status::set_last_error("f", &long);
    let m = message();
    assert!(m.len() < LAST_ERROR_CAPACITY && m.len() > LAST_ERROR_CAPACITY - 4);
    assert!(m.starts_with("f: éé"));
    crate::status::set_last_error("f", "a\0b");
    assert_eq!(message(), "f: a?b");
}

#[test]
fn a_panic_becomes_an_internal_error() {
    let st = crate::status::guard("psm_test", || panic!("boom"));
    assert_failed(
        st,
        PsmStatus::PsmErrInternal,
        &["psm_test", "Rust panic", "boom"],
    );
    let v = crate::status::guard_value("psm_test", 7, || -> i32 { panic!("bang") });
    assert_eq!(v, 7);
    assert!(message().contains("bang"));
}

#[test]
fn version_matches_cargo_toml() {
    assert_eq!(text(psm_version()), env!("CARGO_PKG_VERSION"));
    let major: u32 = env!("CARGO_PKG_VERSION_MAJOR").parse().unwrap();
    let minor: u32 = env!("CARGO_PKG_VERSION_MINOR").parse().unwrap();
    let patch: u32 = env!("CARGO_PKG_VERSION_PATCH").parse().unwrap();
    assert_eq!(psm_version_number(), major * 10_000 + minor * 100 + patch);
}
