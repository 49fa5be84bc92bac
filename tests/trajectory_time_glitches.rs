//! Rows stamped ahead in time. A run of up to `MAX_FORWARD_GLITCH_ROWS` (4) rows later
//! than the rows that follow them, which continue from the row before the run, is the
//! outlier: those rows are `time_not_monotonic`, not every row after them. A real gap
//! followed by data at the new time base stays a gap, also when one row just after it
//! is stamped back: the row after that one shows which time base the record follows.
//! (One forward row, also the first, is in trajectory_edge_records.rs.)

mod trajectory_common;
use psmodel::trajectory::process::MAX_FORWARD_GLITCH_ROWS;
use psmodel::trajectory::{FlightProcessor, PointOutput, Sample, Summary, TrajectoryOptions};
use trajectory_common::{a320, bridged_rows, cruise, exact_cruise_fuel_kg, M0};

/// Streams the samples; returns the outputs, the summary and the most points held.
fn run(s: Vec<Sample>) -> (Vec<PointOutput>, Summary, usize) {
    let mut p = FlightProcessor::new(a320(), M0, TrajectoryOptions::default()).unwrap();
    let (mut out, mut most) = (Vec::new(), 0);
    for x in s {
        p.push(x, ());
        most = most.max(p.buffered_points());
        while let Some((o, ())) = p.next_output() {
            out.push(o);
        }
    }
    p.finish();
    while let Some((o, ())) = p.next_output() {
        out.push(o);
    }
    (out, p.summary().clone(), most)
}

/// Trip fuel against the steady cruise over the record's good span. Both integrate the
/// same ODE with RK4 (1-s steps here, up to 60-s steps across a gap); in steady cruise
/// ṁ_f depends on the mass alone and barely, so the step error is below 1e-12
/// (measured: under 1e-13). 1e-9 relative leaves room for rounding; one second of
/// cruise left out or counted twice would be 3e-4 of an hour's fuel.
fn assert_trip_fuel(s: &Summary, duration_s: f64) {
    let expected = exact_cruise_fuel_kg(0.0, duration_s);
    let rel = s.trip_fuel_kg / expected - 1.0;
    assert!(
        rel.abs() < 1e-9,
        "trip fuel {} vs {expected} kg ({rel:+e})",
        s.trip_fuel_kg
    );
    assert!((s.duration_s - duration_s).abs() < 1e-9, "{}", s.duration_s);
}

#[test]
fn two_rows_stamped_ahead_are_two_bad_rows() {
    // Rows 1800 and 1801 are stamped 1e6 s ahead, consistently with each other; row
    // 1802 is back on the record's time base. Before, rows 1802..3599 were all
    // time_not_monotonic (none later than 1,001,801 s): 1,800 bridged, half the fuel.
    let mut s = cruise((0..3600).map(f64::from));
    s[1800].time_s += 1.0e6;
    s[1801].time_s += 1.0e6;
    let (out, s, most) = run(s);
    assert_eq!(out.len(), 3600);
    assert_eq!(bridged_rows(&out), vec![1800, 1801]);
    assert_eq!(
        out[1800].status.to_string(),
        "bridged|time_not_monotonic:time_s=1001800 (next point at 1802)"
    );
    assert_eq!(
        out[1801].status.to_string(),
        "bridged|time_not_monotonic:time_s=1001801 (next point at 1802)"
    );
    // No gap either side: the 3-s interval 1799 → 1802 is within 3 sampling intervals.
    assert!(out.iter().all(|o| !o.status.after_gap));
    assert_eq!(s.bridged_by_reason["time_not_monotonic"], 2);
    assert!((s.longest_interval_s - 3.0).abs() < 1e-12);
    // The bridged rows take the mass on the line 1799 → 1802 at their last usable time,
    // 1799 s (their own is not): the mass of row 1799.
    assert_eq!(out[1800].mass_kg, out[1799].mass_kg);
    assert!(out.windows(2).all(|w| w[1].mass_kg <= w[0].mass_kg));
    assert!(most < 80, "{most}");
    // An hour of steady cruise at 66 t, as if the two rows had never been recorded.
    assert!((2_200.0..2_700.0).contains(&s.trip_fuel_kg));
    assert_trip_fuel(&s, 3599.0);
}

#[test]
fn up_to_four_rows_ahead_are_recognised_five_are_taken_as_the_time() {
    assert_eq!(MAX_FORWARD_GLITCH_ROWS, 4);
    for n in 1..=MAX_FORWARD_GLITCH_ROWS {
        let mut s = cruise((0..1200).map(f64::from));
        for x in &mut s[600..600 + n] {
            x.time_s += 5_000.0;
        }
        let (out, s, _) = run(s);
        assert_eq!(
            bridged_rows(&out),
            (600..600 + n).collect::<Vec<_>>(),
            "n={n}"
        );
        let expected = format!(
            "bridged|time_not_monotonic:time_s={} (next point at {})",
            5_600 + n - 1,
            600 + n
        );
        assert_eq!(out[600 + n - 1].status.to_string(), expected, "n={n}");
        assert_trip_fuel(&s, 1199.0);
    }
    // Five rows ahead are taken as the time (a real jump forward); the rows after them
    // are earlier, so time_not_monotonic until the record passes 5,604 s (never here).
    // The bound keeps the rows held back for this check to 4.
    let mut s = cruise((0..1200).map(f64::from));
    for x in &mut s[600..605] {
        x.time_s += 5_000.0;
    }
    let (out, s, _) = run(s);
    assert_eq!(bridged_rows(&out), (605..1200).collect::<Vec<_>>());
    assert_eq!(
        out[605].status.to_string(),
        "bridged|time_not_monotonic:time_s=605 (previous point at 5604)"
    );
    assert!(out[600].status.after_gap);
    // 0..599 s, then the five rows at 5,600..5,604 s: the interval between is a
    // 5,001-s gap, integrated across.
    assert_eq!(s.long_intervals, 1);
    assert!((s.longest_interval_s - 5_001.0).abs() < 1e-9);
}

#[test]
fn the_first_rows_stamped_ahead_are_the_outliers() {
    let mut s = cruise((0..600).map(f64::from));
    s[0].time_s = 1.0e6;
    s[1].time_s = 1.0e6 + 1.0;
    let (out, s, _) = run(s);
    assert_eq!(bridged_rows(&out), vec![0, 1]);
    assert_eq!(
        out[0].status.to_string(),
        "bridged|time_not_monotonic:time_s=1000000 (next point at 2)"
    );
    // No usable time before them: they take the initial mass (the mass never rises).
    assert_eq!(out[0].mass_kg, M0);
    assert_eq!(out[2].mass_kg, M0);
    assert_trip_fuel(&s, 597.0);
}

#[test]
fn a_real_gap_followed_by_data_is_a_gap() {
    // Half an hour of data, 30 min without, half an hour: the record continues at the
    // new time base, so nothing is a glitch.
    let times = (0..=1800).chain(3600..=5400).map(f64::from);
    let (out, s, _) = run(cruise(times));
    assert_eq!(out.len(), 3602);
    assert!(bridged_rows(&out).is_empty(), "{:?}", s.bridged_by_reason);
    let gaps: Vec<f64> = out
        .iter()
        .filter(|o| o.status.after_gap)
        .map(|o| o.time_s)
        .collect();
    assert_eq!(gaps, vec![3600.0]);
    assert_eq!(out[1801].status.to_string(), "ok|after_gap|long_interval");
    // The state is steady across the gap: the whole 1.5 h is integrated exactly.
    assert_trip_fuel(&s, 5400.0);
}

#[test]
fn one_row_stamped_back_just_after_a_gap_leaves_the_gap() {
    // After the 30-min gap, a row stamped 1810 s comes right after 3600 s (first case)
    // or after 3600 and 3601 s (second): it could be the rows after the gap that are
    // ahead, but the next row, 3601 or 3602 s, continues from them. So the gap stands
    // and the row stamped back is the outlier. Before, in the first case, the row at
    // 3600 s was taken as a forward glitch and the row at 1810 s was integrated.
    for after_gap in [1, 2] {
        let mut times: Vec<f64> = (0..=1800).map(f64::from).collect();
        times.extend((0..after_gap).map(|k| 3600.0 + f64::from(k)));
        times.push(1810.0);
        times.extend((3600 + after_gap..=5400).map(f64::from));
        let (out, s, _) = run(cruise(times.into_iter()));
        assert_eq!(out.len(), 3603);
        let back = 1801 + after_gap as usize;
        assert_eq!(bridged_rows(&out), vec![back], "{after_gap}");
        assert_eq!(
            out[back].status.to_string(),
            format!(
                "bridged|time_not_monotonic:time_s=1810 (previous point at {})",
                3600 + after_gap - 1
            )
        );
        assert_eq!(
            out[1801].status.to_string(),
            "ok|after_gap|long_interval",
            "{after_gap}"
        );
        assert_eq!(s.bridged_by_reason["time_not_monotonic"], 1);
        assert_trip_fuel(&s, 5400.0);
    }
}
