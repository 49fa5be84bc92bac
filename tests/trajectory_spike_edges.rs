//! Spikes where the spike test has neighbours on one side only: the first and last rows
//! of a record and the rows next to a gap. With two or more neighbours on each side the
//! test is the two-sided robust line; with fewer on one side, the robust line through
//! all the neighbours (at least 4 on the other side) extrapolated to the row; with
//! fewer still, the row is not tested and its status says `spike_unchecked`. Before,
//! such rows were not tested at all: a spike there was integrated, and its raw value
//! bent the smoothed rate of climb or acceleration of its neighbours.

mod trajectory_common;
use psmodel::trajectory::{
    run_trajectory, BadData, PointOutput, Sample, Speed, StatusKind, Summary, TrajectoryOptions,
};
use trajectory_common::{
    a320, bridged_rows, cruise, exact_cruise_fuel_kg, run, sample_flight_samples, M0,
};

/// The smoothed rates of the good rows: exactly 0 on this steady record unless a spike
/// got into a window (before the fix, a 12-FL spike in the first row gave row 1 a rate
/// of climb of −7.2 m/s and row 15 −2.2 m/s; a 30-m/s speed spike in the last row gave
/// row 598 +0.59 m/s²). 1e-9 is rounding.
fn assert_steady_rates(out: &[PointOutput], rows: impl Iterator<Item = usize>) {
    for i in rows {
        let o = &out[i];
        assert_eq!(o.status.kind, StatusKind::Ok, "row {i}: {}", o.status);
        assert!(
            o.rate_of_climb_m_s.abs() < 1e-9,
            "row {i}: {}",
            o.rate_of_climb_m_s
        );
        assert!(
            o.true_airspeed_rate_m_s2.abs() < 1e-9,
            "row {i}: {}",
            o.true_airspeed_rate_m_s2
        );
    }
}

/// Trip fuel against the steady cruise: the same ODE with RK4, 1-s steps against the
/// processor's one step per interval (2 steps across the 102-s interval of a bridged
/// gap); in steady cruise ṁ_f depends on the mass alone and barely, so they agree to
/// below 1e-12 (measured: under 2e-13): 1e-9 relative. A spike integrated instead was
/// −0.7 % (first row) and +2.2 % (last row) of these 10 minutes.
fn assert_trip_fuel(s: &Summary, duration_s: f64) {
    let expected = exact_cruise_fuel_kg(0.0, duration_s);
    let rel = s.trip_fuel_kg / expected - 1.0;
    assert!(
        rel.abs() < 1e-9,
        "trip fuel {} vs {expected} kg ({rel:+e})",
        s.trip_fuel_kg
    );
}

#[test]
fn a_spike_in_the_first_row_is_caught() {
    // FL 362 at the first row of a level cruise at FL 350: no neighbour before it.
    let mut s = cruise((0..600).map(f64::from));
    s[0].flight_level += 12.0;
    let (out, s) = run(s);
    assert_eq!(bridged_rows(&out), vec![0]);
    assert_eq!(
        out[0].status.to_string(),
        "bridged|spike_altitude:flight_level=362 (local fit 350 ±3)"
    );
    // Its neighbours' rates of climb are untouched (before: −7.2 m/s at row 1).
    assert_steady_rates(&out, 1..600);
    // The integration starts at the first good row, with the initial mass.
    assert_eq!(out[0].mass_kg, M0);
    assert_eq!(out[1].mass_kg, M0);
    assert_trip_fuel(&s, 598.0);
}

#[test]
fn a_spike_in_the_last_row_is_caught_and_bridges_nothing() {
    // 260 m/s at the last row: 30 m/s off the line through the rows before it.
    let mut s = cruise((0..600).map(f64::from));
    s[599].speed = Speed::TrueAirspeed(260.0);
    let (out, s) = run(s);
    assert_eq!(bridged_rows(&out), vec![599]);
    assert_eq!(
        out[599].status.to_string(),
        "bridged|spike_speed:true_airspeed_m_s=260 (local fit 230 ±15)"
    );
    assert_steady_rates(&out, 0..599);
    // Nothing after it to bridge to: it keeps the mass of the last good row, which is
    // where the trip ends.
    assert_eq!(out[599].mass_kg, out[598].mass_kg);
    assert_eq!(s.final_mass_kg, out[598].mass_kg);
    assert!((s.duration_s - 598.0).abs() < 1e-12);
    assert_trip_fuel(&s, 598.0);
}

#[test]
fn spikes_in_the_second_and_penultimate_rows_are_caught() {
    // One neighbour on the short side: the robust line through all nine neighbours.
    let mut s = cruise((0..600).map(f64::from));
    s[1].flight_level -= 12.0;
    s[598].speed = Speed::TrueAirspeed(200.0);
    let (out, s) = run(s);
    assert_eq!(bridged_rows(&out), vec![1, 598]);
    assert_eq!(
        out[1].status.kind,
        StatusKind::Bridged(BadData::SpikeAltitude)
    );
    assert_eq!(
        out[598].status.kind,
        StatusKind::Bridged(BadData::SpikeSpeed)
    );
    assert_steady_rates(&out, (0..1).chain(2..598).chain(599..600));
    assert_trip_fuel(&s, 599.0);
}

#[test]
fn a_spike_at_the_start_of_a_climb_is_measured_from_the_climb() {
    // A record starting in a 2,500 ft/min climb from FL 50, accelerating: the line
    // through the rows after the first extrapolates the climb to FL 50 exactly.
    let r = 2500.0 / 6000.0;
    let mut s: Vec<Sample> = (0..600)
        .map(|k| {
            let t = f64::from(k);
            Sample::new(t, 50.0 + r * t, Speed::TrueAirspeed(150.0 + 0.1 * t))
        })
        .collect();
    s[0].flight_level += 10.0;
    let (out, _) = run(s);
    assert_eq!(bridged_rows(&out), vec![0]);
    assert_eq!(
        out[0].status.to_string(),
        "bridged|spike_altitude:flight_level=60 (local fit 50 ±3)"
    );
    // Rows 1.. have the exact climb (ISA, constant g: 1 FL/s is 30.48 m/s) and
    // acceleration from their (one-sided near the start) fits.
    for o in &out[1..590] {
        assert!(
            (o.rate_of_climb_m_s - r * 30.48).abs() < 1e-6,
            "t={}",
            o.time_s
        );
        assert!(
            (o.true_airspeed_rate_m_s2 - 0.1).abs() < 1e-9,
            "t={}",
            o.time_s
        );
    }
}

#[test]
fn spikes_next_to_a_gap_are_caught() {
    // Cruise 0..=300 s and 400..=700 s; a 12-FL spike in the last row before the gap and
    // a 30-m/s one in the first row after it. Their windows (±15 s) hold nothing across
    // the 100-s gap.
    let times = (0..=300).chain(400..=700).map(f64::from);
    let mut s = cruise(times);
    s[300].flight_level += 12.0;
    s[301].speed = Speed::TrueAirspeed(260.0);
    let (out, s) = run(s);
    assert_eq!(out[301].time_s, 400.0);
    assert_eq!(bridged_rows(&out), vec![300, 301]);
    assert_eq!(
        out[300].status.to_string(),
        "bridged|spike_altitude:flight_level=362 (local fit 350 ±3)"
    );
    // The bridged row after the gap still says it follows one.
    assert_eq!(
        out[301].status.to_string(),
        "bridged|spike_speed:true_airspeed_m_s=260 (local fit 230 ±15)|after_gap"
    );
    assert_steady_rates(&out, (0..300).chain(302..602));
    // The next good row follows the 102-s interval 299 → 401 s.
    assert_eq!(out[302].status.to_string(), "ok");
    assert!((s.longest_interval_s - 102.0).abs() < 1e-12);
    assert_trip_fuel(&s, 700.0);
}

#[test]
fn rows_with_too_few_neighbours_say_so() {
    // Two rows alone between two gaps: each has one neighbour within ±15 s, too few to
    // tell a spike from a manoeuvre. They are integrated, flagged and counted.
    let times = (0..=300).chain(400..=401).chain(500..=800).map(f64::from);
    let (out, s) = run(cruise(times));
    assert_eq!(out[301].time_s, 400.0);
    assert_eq!(out[301].status.to_string(), "ok|after_gap|spike_unchecked");
    assert_eq!(out[302].status.to_string(), "ok|spike_unchecked");
    assert_eq!(out[303].status.to_string(), "ok|after_gap");
    let unchecked: Vec<usize> = (0..out.len())
        .filter(|&i| out[i].status.spike_unchecked)
        .collect();
    assert_eq!(unchecked, vec![301, 302]);
    assert_eq!(s.points_spike_unchecked, 2);
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("2 points") && w.contains("spike_unchecked")),
        "{:?}",
        s.warnings
    );
    assert!(bridged_rows(&out).is_empty());
    assert_trip_fuel(&s, 800.0);
}

#[test]
fn without_smoothing_the_sample_flights_spike_is_still_caught() {
    // The spike test looks at least ±15 s around a row whatever the smoothing window.
    // Before, with --smoothing-s 0 it had no neighbours: the FL 382 spike (row 3650)
    // was integrated and its neighbours' ±184 m/s rates of climb were model_rejected.
    let samples = sample_flight_samples();
    let o = TrajectoryOptions {
        smoothing_window_s: 0.0,
        ..TrajectoryOptions::default()
    };
    let (out, s) = run_trajectory(a320(), 69_000.0, samples, o).unwrap();
    assert_eq!(bridged_rows(&out), vec![1339, 3650, 4654]);
    assert_eq!(
        out[3650].status.to_string(),
        "bridged|spike_altitude:flight_level=382 (local fit 370 ±3)"
    );
    assert_eq!(s.points_spike_unchecked, 0);
    assert_eq!(out.iter().filter(|o| o.status.after_gap).count(), 1);
}
