//! The `after_gap` status marks a real gap in the sampling: an interval longer than the
//! smoothing window, than `GAP_INTERVAL_FACTOR` (3) typical sampling intervals (the
//! median of the last 15) and than `GAP_MIN_S` (1 s). Before, an interval was a gap
//! whenever it was longer than the window (at least 1 s), so with `--smoothing-s 0` or
//! any record sampled more coarsely than the window every row was `after_gap`.
//!
//! The mass integration does not depend on the flag; each test also checks the trip
//! fuel against the point model integrated along the exact (steady) state.

mod trajectory_common;
use psmodel::trajectory::{run_trajectory, PointOutput, Sample, Summary, TrajectoryOptions};
use trajectory_common::{a320, cruise, exact_cruise_fuel_kg, sample_flight_samples, M0};

fn run(s: Vec<Sample>, smoothing_window_s: f64) -> (Vec<PointOutput>, Summary) {
    let o = TrajectoryOptions {
        smoothing_window_s,
        ..TrajectoryOptions::default()
    };
    run_trajectory(a320(), M0, s, o).unwrap()
}

fn gap_times(out: &[PointOutput]) -> Vec<f64> {
    out.iter()
        .filter(|o| o.status.after_gap)
        .map(|o| o.time_s)
        .collect()
}

/// The processor's RK4 (one step per interval up to 60 s) against 1-s steps on the same
/// ODE: in steady cruise ṁ_f depends on the mass alone and barely, so RK4's step error
/// is below 1e-12 even for 60-s steps (measured: under 1e-13); 1e-9 leaves room for
/// rounding over thousands of steps and still catches any interval left out or counted
/// twice (one 10-s interval is 7 kg, 3e-3 of the hour; one second 3e-4).
const RK4_STEP_TOLERANCE: f64 = 1e-9;

fn assert_trip_fuel(s: &Summary, t0: f64, t1: f64) {
    let expected = exact_cruise_fuel_kg(t0, t1);
    let rel = s.trip_fuel_kg / expected - 1.0;
    assert!(
        rel.abs() < RK4_STEP_TOLERANCE,
        "trip fuel {} vs {expected} kg ({rel:+e})",
        s.trip_fuel_kg
    );
}

#[test]
fn no_smoothing_on_a_10_s_record_marks_only_the_real_gap() {
    // Every 10 s for an hour, without 1210..=1290: one 100-s interval, ending at 1300.
    let times = (0..=360)
        .map(|k| 10.0 * f64::from(k))
        .filter(|t| !(1210.0..=1290.0).contains(t));
    let (out, s) = run(cruise(times), 0.0);
    assert_eq!(out.len(), 352);
    assert_eq!(s.points_bridged, 0, "{:?}", s.bridged_by_reason);
    // 100 s > max(0 s window, 3 × 10 s, 1 s); the 10-s intervals are the sampling.
    assert_eq!(gap_times(&out), vec![1300.0]);
    assert_eq!(out[121].status.to_string(), "ok|after_gap");
    // The spike window (±45 s: 4.5 sampling intervals) holds 4 rows on the far side of
    // each row next to the gap, enough for the one-sided test; nothing else is flagged
    // (trajectory_spike_sampling.rs has the spike test on coarse records).
    assert_eq!(out[120].status.to_string(), "ok");
    assert_eq!(s.points_spike_unchecked, 0);
    assert!((s.longest_interval_s - 100.0).abs() < 1e-12);
    assert_eq!(s.long_intervals, 0);
    // 2.4 t in the hour at FL 350.
    assert!(
        (2_200.0..2_700.0).contains(&s.trip_fuel_kg),
        "{}",
        s.trip_fuel_kg
    );
    assert_trip_fuel(&s, 0.0, 3600.0);
}

#[test]
fn default_window_on_a_60_s_record_marks_only_the_real_gap() {
    // An ADS-B-like record, one point a minute for 2 h, without 1800..=2100: a 420-s
    // interval (also a long interval, > 300 s). With the 30-s window every 60-s
    // interval used to be a gap.
    let times = (0..=120)
        .map(|k| 60.0 * f64::from(k))
        .filter(|t| !(1800.0..=2100.0).contains(t));
    let (out, s) = run(cruise(times), 30.0);
    assert_eq!(out.len(), 115);
    assert_eq!(gap_times(&out), vec![2160.0]);
    assert_eq!(s.long_intervals, 1);
    assert!((s.longest_interval_s - 420.0).abs() < 1e-12);
    assert_trip_fuel(&s, 0.0, 7200.0);
}

#[test]
fn at_1_hz_without_smoothing_more_than_two_missing_rows_are_a_gap() {
    // 1 Hz, without row 100 (a 2-s interval), rows 200..=201 (3 s) and 300..=302 (4 s):
    // only the 4-s interval is longer than 3 typical intervals. Before, all three were
    // gaps (longer than max(0, 1 s)).
    let times = (0..=600)
        .filter(|t| !(*t == 100 || (200..=201).contains(t) || (300..=302).contains(t)))
        .map(f64::from);
    let (out, s) = run(cruise(times), 0.0);
    assert_eq!(out.len(), 595);
    assert_eq!(gap_times(&out), vec![303.0]);
    assert_eq!(s.points_bridged, 0);
    assert_trip_fuel(&s, 0.0, 600.0);
}

#[test]
fn the_first_interval_is_judged_against_the_next() {
    // No sampling interval is known before the second row: its interval is compared
    // with the one after it. A 100-s first interval then 1 Hz is a gap ...
    let times = std::iter::once(0.0).chain((100..=400).map(f64::from));
    let (out, s) = run(cruise(times), 0.0);
    assert_eq!(gap_times(&out), vec![100.0]);
    assert_trip_fuel(&s, 0.0, 400.0);
    // ... a 10-s first interval of a 10-s record is not (it was, with --smoothing-s 0).
    let (out, _) = run(cruise((0..=60).map(|k| 10.0 * f64::from(k))), 0.0);
    assert!(gap_times(&out).is_empty(), "{:?}", gap_times(&out));
    // A record of two rows has nothing to compare with: the window and 1 s decide.
    let (out, _) = run(cruise([0.0, 10.0].into_iter()), 0.0);
    assert_eq!(gap_times(&out), vec![10.0]);
    let (out, _) = run(cruise([0.0, 10.0].into_iter()), 30.0);
    assert!(gap_times(&out).is_empty());
}

#[test]
fn a_change_of_sampling_rate_marks_only_its_first_intervals() {
    // 1 Hz for 10 min, then every 10 s: the first 8 intervals at the new rate are
    // longer than 3 typical ones (the median of the last 15 is still 1 s); from the 9th
    // the median is 10 s.
    let times = (0..=600).chain((61..=120).map(|k| 10 * k)).map(f64::from);
    let (out, s) = run(cruise(times), 0.0);
    let expected: Vec<f64> = (61..=68).map(|k| 10.0 * f64::from(k)).collect();
    assert_eq!(gap_times(&out), expected);
    assert_trip_fuel(&s, 0.0, 1200.0);
}

#[test]
fn the_sample_flight_keeps_its_one_gap_and_its_numbers() {
    // Default options: only the 31-s dropout (06:44:35 to 06:45:06, row 2677) is a gap,
    // as before the rule changed; the statuses and masses do not depend on it.
    let samples = sample_flight_samples();
    let start = samples[0].time_s;
    let (out, s) = run_trajectory(a320(), 69_000.0, samples, TrajectoryOptions::default()).unwrap();
    let gaps: Vec<usize> = (0..out.len())
        .filter(|&i| out[i].status.after_gap)
        .collect();
    assert_eq!(gaps, vec![2677]);
    assert_eq!(out[2677].time_s - start, 2706.0);
    assert_eq!(out[2677].time_s - out[2676].time_s, 31.0);
    // `psmodel flight data/sample_flight.csv --aircraft A320 --initial-mass-kg 69000`
    // before and after the change: 4,350.842 kg.
    assert!(
        (s.trip_fuel_kg - 4_350.842).abs() < 1e-3,
        "{}",
        s.trip_fuel_kg
    );
    assert_eq!(s.points_bridged, 3);
}
