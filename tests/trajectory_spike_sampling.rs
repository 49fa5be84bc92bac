//! The spike test on records sampled more coarsely than 1 Hz (ADS-B and flight-data
//! exports every 10, 30 or 60 s). Its window is at least ±15 s and at least
//! `SPIKE_WINDOW_INTERVALS` (4.5) typical sampling intervals, up to ±300 s, so every row
//! of a regular record has the neighbours the test needs; a point is a spike when it is
//! off the robust line through its neighbours by more than the threshold and than 5
//! times their own median distance from it, and, with neighbours on both sides, off
//! the lines through each side's too (a corner or a step is not a spike). Before, with
//! ±15 s only, a record sampled more coarsely than every 7.5 s had no row tested: every
//! row was `spike_unchecked`.

mod trajectory_common;
use psmodel::trajectory::process::{SPIKE_MAX_HALF_WINDOW_S, SPIKE_WINDOW_INTERVALS};
use psmodel::trajectory::{
    run_trajectory, BadData, PointOutput, Sample, Speed, StatusKind, Summary, TrajectoryOptions,
};
use trajectory_common::{
    a320, bridged_rows, cruise, exact_cruise_fuel_kg, run, sample_flight_samples, TAS_M_S,
};

/// Every `step_s` from `t0` to `t1` (inclusive).
fn every(step_s: f64, t0: f64, t1: f64) -> impl Iterator<Item = f64> {
    let n = ((t1 - t0) / step_s).round() as u32;
    (0..=n).map(move |k| t0 + step_s * f64::from(k))
}

/// A profile with the corners a coarse record cuts: from FL 100 at 180 m/s a 2,500
/// ft/min climb accelerating at 0.1 m/s² to 230 m/s (at 500 s), level-off at FL 350
/// (600 s), cruise, a 2,500 ft/min descent from 3,000 s to FL 100 (3,600 s), level to
/// 4,200 s.
fn profile(t: f64) -> (f64, f64) {
    let r = 2500.0 / 6000.0;
    let fl = if t < 600.0 {
        100.0 + r * t
    } else if t < 3000.0 {
        350.0
    } else if t < 3600.0 {
        350.0 - r * (t - 3000.0)
    } else {
        100.0
    };
    (fl, (180.0 + 0.1 * t).min(TAS_M_S))
}

fn profile_record(times: impl Iterator<Item = f64>) -> Vec<Sample> {
    times
        .map(|t| {
            let (fl, v) = profile(t);
            Sample::new(t, fl, Speed::TrueAirspeed(v))
        })
        .collect()
}

fn unchecked_rows(out: &[PointOutput]) -> Vec<usize> {
    (0..out.len())
        .filter(|&i| out[i].status.spike_unchecked)
        .collect()
}

/// Trip fuel against the steady cruise: RK4 with one step per interval (up to 60 s)
/// against 1-s steps on the same ODE; in steady cruise ṁ_f depends on the mass alone
/// and barely, so they agree to below 1e-12: 1e-9 relative (one 10-s interval left out
/// would be 3e-3).
fn assert_cruise_fuel(s: &Summary, duration_s: f64) {
    let expected = exact_cruise_fuel_kg(0.0, duration_s);
    let rel = s.trip_fuel_kg / expected - 1.0;
    assert!(
        rel.abs() < 1e-9,
        "trip fuel {} vs {expected} kg ({rel:+e})",
        s.trip_fuel_kg
    );
}

#[test]
fn every_row_of_a_10_s_record_is_tested() {
    // One hour every 10 s: the window is ±45 s, 4 neighbours each side; the first and
    // last rows have 4 on one side, enough for the one-sided test. Before: all 361
    // rows spike_unchecked.
    let (out, s) = run(cruise(every(10.0, 0.0, 3600.0)));
    assert_eq!(out.len(), 361);
    assert_eq!(unchecked_rows(&out), Vec::<usize>::new());
    assert_eq!(s.points_spike_unchecked, 0);
    assert!(bridged_rows(&out).is_empty());
    assert!(out.iter().all(|o| o.status.to_string() == "ok"));
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_cruise_fuel(&s, 3600.0);
}

#[test]
fn every_row_of_a_60_s_record_is_tested() {
    // Two hours every 60 s: the window is ±270 s. Before: all 121 rows unchecked.
    let (out, s) = run(cruise(every(60.0, 0.0, 7200.0)));
    assert_eq!(out.len(), 121);
    assert_eq!(s.points_spike_unchecked, 0);
    assert!(out.iter().all(|o| o.status.to_string() == "ok"));
    assert_cruise_fuel(&s, 7200.0);
}

#[test]
fn jittery_10_s_times_keep_every_row_tested() {
    // A receiver's stamps, whole seconds about 10 s apart (intervals of 8 to 12 s): the
    // half interval in the window's 4.5 keeps a fourth neighbour in it at the ends.
    let jitter = [0.0, 1.0, -1.0, 0.0, 1.0, 0.0, -1.0, 1.0, -1.0, 0.0];
    let times = (0..=360).map(|k| 10.0 * f64::from(k) + jitter[k as usize % jitter.len()]);
    let (out, s) = run(cruise(times));
    assert_eq!(s.points_spike_unchecked, 0);
    assert!(bridged_rows(&out).is_empty());
}

#[test]
fn an_altitude_spike_in_a_30_s_record_is_caught() {
    // A 1,000-ft spike in the middle of a 30-s climb record (row 10, t = 300 s, FL 225),
    // with the corners of `profile` around it.
    let times = || every(30.0, 0.0, 4200.0);
    let clean = profile_record(times());
    let mut spiked = clean.clone();
    spiked[10].flight_level += 10.0;
    let (out_clean, s_clean) = run(clean);
    let (out, s) = run(spiked);
    assert_eq!(bridged_rows(&out_clean), Vec::<usize>::new());
    assert_eq!(bridged_rows(&out), vec![10]);
    assert_eq!(
        out[10].status.to_string(),
        "bridged|spike_altitude:flight_level=235 (local fit 225 ±3)"
    );
    assert_eq!(s.points_spike_unchecked, 0);
    // Bridged, the row is left out of the integration: the record without it, to
    // rounding.
    let mut without = profile_record(times());
    without.remove(10);
    let (_, s_without) = run(without);
    let rel = s.trip_fuel_kg / s_without.trip_fuel_kg - 1.0;
    assert!(rel.abs() < 1e-12, "{rel:+e}");
    // Against the spike-free record the difference is one 60-s interval where it has
    // two of 30 s: the state is taken linear in time across an interval, and the Mach
    // number (true airspeed over a speed of sound that changes with the flight level)
    // is not quite linear (measured: +2.1 g, 6.2e-7 of the trip fuel). 1e-5 (33 g)
    // allows for that; integrated as it was before (every row of a 30-s record
    // spike_unchecked), the spike gave its neighbours rates of climb of 17.8 and
    // 7.6 m/s instead of 12.7 and added 1.0 kg (3.0e-4).
    let rel = s.trip_fuel_kg / s_clean.trip_fuel_kg - 1.0;
    assert!(
        rel.abs() < 1e-5,
        "{} vs {} kg ({rel:+e})",
        s.trip_fuel_kg,
        s_clean.trip_fuel_kg
    );
    // The neighbours keep their rates of climb.
    for k in [9, 11] {
        assert_eq!(out[k].status.to_string(), "ok");
        assert!(
            (out[k].rate_of_climb_m_s - out_clean[k].rate_of_climb_m_s).abs() < 1e-9,
            "row {k}: {} vs {}",
            out[k].rate_of_climb_m_s,
            out_clean[k].rate_of_climb_m_s
        );
    }
}

#[test]
fn level_offs_and_speed_changes_in_coarse_records_are_not_spikes() {
    // The corners of `profile` (end of the acceleration, level-off, top of descent,
    // bottom of descent) fall on a sample or between samples. With 4 neighbours each
    // side the line across a corner misses the point at it by 1.25 times the change of
    // the climb rate over one interval: 31 FL (3,100 ft) for these level-offs at 60 s.
    // The neighbours' own scatter about that line and the line through one side's
    // neighbours tell it from a spike (with the 300-ft threshold alone, the sample
    // flight every 60 s had 39 of its 111 rows bridged as spikes).
    for step in [10.0, 30.0, 60.0] {
        for offset in [0.0, 0.3 * step, 0.7 * step] {
            let (out, s) = run(profile_record(every(step, offset, 4200.0 - step + offset)));
            assert_eq!(
                bridged_rows(&out),
                Vec::<usize>::new(),
                "every {step} s from {offset} s: {:?}",
                bridged_rows(&out)
                    .iter()
                    .map(|&i| out[i].status.to_string())
                    .collect::<Vec<_>>()
            );
            assert_eq!(
                s.points_spike_unchecked, 0,
                "every {step} s from {offset} s"
            );
        }
    }
}

#[test]
fn the_sample_flight_every_10_30_and_60_s() {
    // The sample flight (1 Hz, recorder noise, a 1,200-ft spike at row 3650) thinned to
    // every 10th, 30th and 60th row: no row is unchecked or wrongly bridged; the spike
    // is in the 10-s record and caught there. Before: every row spike_unchecked.
    let samples = sample_flight_samples();
    let run_every = |n: usize| {
        let thinned: Vec<Sample> = samples.iter().step_by(n).copied().collect();
        run_trajectory(a320(), 69_000.0, thinned, TrajectoryOptions::default()).unwrap()
    };
    let (_, s1) = run_trajectory(
        a320(),
        69_000.0,
        samples.clone(),
        TrajectoryOptions::default(),
    )
    .unwrap();
    for n in [10, 30, 60] {
        let (out, s) = run_every(n);
        assert_eq!(s.points_spike_unchecked, 0, "every {n}th row");
        let spikes: Vec<String> = out
            .iter()
            .filter(|o| {
                matches!(
                    o.status.kind,
                    StatusKind::Bridged(BadData::SpikeAltitude | BadData::SpikeSpeed)
                )
            })
            .map(|o| o.status.to_string())
            .collect();
        let expected: Vec<&str> = if n == 10 {
            vec!["bridged|spike_altitude:flight_level=382 (local fit 370 ±3)"]
        } else {
            vec![]
        };
        assert_eq!(spikes, expected, "every {n}th row");
        // The thinned records cut the corners of the profile (the take-off roll, the
        // level-offs): +0.014 %, −0.87 % and −1.9 % of the 1-Hz trip fuel (measured).
        // With nothing bridged, the 30th and 60th are what they were when no row of
        // them was tested; the 10th was 2.5 kg more with the spike integrated.
        let rel = s.trip_fuel_kg / s1.trip_fuel_kg - 1.0;
        assert!(rel.abs() < 0.025, "every {n}th row: {rel:+e}");
    }
}

#[test]
fn records_too_coarse_for_the_window_say_so() {
    // Every 120 s the window is at most ±300 s: 2 neighbours each side, so the middle
    // rows are tested, the first two and the last two (fewer than 4 on their one side)
    // are not. Every 300 s no row has 2 neighbours on each side or 4 on one.
    const { assert!(SPIKE_MAX_HALF_WINDOW_S == 300.0) };
    const { assert!(SPIKE_WINDOW_INTERVALS * 120.0 > SPIKE_MAX_HALF_WINDOW_S) };
    let (out, s) = run(cruise(every(120.0, 0.0, 7200.0)));
    assert_eq!(out.len(), 61);
    assert_eq!(unchecked_rows(&out), vec![0, 1, 59, 60]);
    assert_eq!(s.points_spike_unchecked, 4);
    assert_eq!(out[0].status.to_string(), "ok|spike_unchecked");
    assert!(
        s.warnings
            .iter()
            .any(|w| w.starts_with("4 points could not be checked for spikes")),
        "{:?}",
        s.warnings
    );
    let (out, s) = run(cruise(every(300.0, 0.0, 7200.0)));
    assert_eq!(s.points_spike_unchecked, out.len() as u64);
    assert_cruise_fuel(&s, 7200.0);
}
