//! `psmodel flight` (the CLI's `flight::process`, compiled in from cli/src) on arbitrary
//! bytes after four option bytes: either a whole-file error (no usable header) or one
//! output row per input row, the summary counting them all, masses finite; on one
//! thread or (option bit 3) on the three threads of a large file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use psmodel::trajectory::TrajectoryOptions;
use psmodel::AircraftDatabase;

// The CLI's modules, compiled in from cli/src (the CLI is a binary, not a library).
#[allow(dead_code)]
#[path = "../../cli/src/common.rs"]
mod common;
#[allow(dead_code)]
#[path = "../../cli/src/flight.rs"]
mod flight;
#[allow(dead_code)]
#[path = "../../cli/src/number.rs"]
mod number;
#[allow(dead_code)]
#[path = "../../cli/src/plot.rs"]
mod plot;

fuzz_target!(|data: &[u8]| {
    let [flags, type_index, mass, window, csv @ ..] = data else {
        return;
    };
    let db = AircraftDatabase::embedded();
    let aircraft = db.by_index(*type_index as usize % db.len()).unwrap();
    let initial_mass_kg = aircraft.mtom_kg * (0.5 + 0.5 * f64::from(*mass) / 255.0);
    let options = TrajectoryOptions {
        smoothing_window_s: f64::from(window % 121),
        lto: flags & 1 != 0,
        filter_envelope: flags & 2 != 0,
        taxi_fuel: flags & 4 != 0,
        ..TrajectoryOptions::default()
    };
    let mut out = Vec::new();
    let mut seen = 0u64;
    let run = flight::Run {
        aircraft,
        initial_mass_kg,
        options,
        roles: &[],
        threads: if flags & 8 != 0 { 3 } else { 1 },
    };
    let result = flight::process(&run, csv, Some(&mut out), |o| {
        seen += 1;
        assert!(o.mass_kg.is_finite() && o.mass_kg > 0.0, "{o:?}");
    });
    let Ok(summary) = result else {
        return;
    };
    let input_rows = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(csv)
        .byte_records()
        .count() as u64;
    assert_eq!(summary.points, input_rows - 1);
    assert_eq!(seen, summary.points);
    let written = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(&out[..])
        .byte_records()
        .count() as u64;
    assert_eq!(written, input_rows);
});
