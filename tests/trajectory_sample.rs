//! The embedded sample flight: regenerated exactly, and its results plausible.

use psmodel::trajectory::synthetic::{sample_flight_csv, SAMPLE_INITIAL_MASS_KG};
use psmodel::trajectory::{
    ColumnMap, FlightProcessor, Phase, PointOutput, StatusKind, Summary, TrajectoryOptions,
};
use psmodel::AircraftDatabase;

const SAMPLE: &str = include_str!("../data/sample_flight.csv");

fn run(text: &str, options: TrajectoryOptions) -> (Vec<PointOutput>, Summary, usize) {
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let names: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let map = ColumnMap::from_header(&refs).unwrap();
    let mut p = FlightProcessor::new(a320, SAMPLE_INITIAL_MASS_KG, options).unwrap();
    let (mut out, mut most_buffered) = (Vec::new(), 0);
    for record in reader.records() {
        let record = record.unwrap();
        p.push(map.parse_row(|i| record.get(i)), ());
        most_buffered = most_buffered.max(p.buffered_points());
        while let Some((o, ())) = p.next_output() {
            out.push(o);
        }
    }
    p.finish();
    while let Some((o, ())) = p.next_output() {
        out.push(o);
    }
    (out, p.summary().clone(), most_buffered)
}

#[test]
fn sample_flight_file_is_regenerated_exactly() {
    // If this fails after a change to the generator, run
    // `cargo run --example make_sample_flight` and commit data/sample_flight.csv.
    let generated = sample_flight_csv();
    assert!(
        generated == SAMPLE,
        "data/sample_flight.csv differs from the generator"
    );
}

#[test]
fn sample_flight_results_are_plausible() {
    let (out, s, most_buffered) = run(SAMPLE, TrajectoryOptions::default());
    assert_eq!(out.len() as u64, s.points);
    assert_eq!(s.points, 6661);
    // The four recorder defects: duplicate row, empty Mach, altitude spike (the 30-s
    // dropout is a gap, not a bad row).
    assert_eq!(s.points_bridged, 3, "{:?}", s.bridged_by_reason);
    assert_eq!(s.bridged_by_reason["duplicate_time"], 1);
    assert_eq!(s.bridged_by_reason["spike_altitude"], 1);
    assert_eq!(s.bridged_by_reason["invalid_speed"], 1);
    assert!(
        (30.0..32.0).contains(&s.longest_interval_s),
        "{}",
        s.longest_interval_s
    );
    // Published A320 cruise fuel flow at FL350, M0.78, ~65 t: about 2.2–2.7 t/h.
    let cruise350: Vec<&PointOutput> = out
        .iter()
        .filter(|o| {
            o.phase == Phase::Cruise
                && (o.flight_level - 350.0).abs() < 1.0
                && o.status.kind == StatusKind::Ok
        })
        .collect();
    assert!(cruise350.len() > 1000);
    let mean_t_h =
        cruise350.iter().map(|o| o.fuel_flow_kg_s).sum::<f64>() / cruise350.len() as f64 * 3.6;
    let mean_mass = cruise350.iter().map(|o| o.mass_kg).sum::<f64>() / cruise350.len() as f64;
    assert!((2.2..2.7).contains(&mean_t_h), "{mean_t_h} t/h");
    assert!((64_000.0..67_000.0).contains(&mean_mass), "{mean_mass}");
    // Every phase is there, in flight order, and the totals add up.
    for name in [
        "ground", "take_off", "climb", "cruise", "descent", "approach",
    ] {
        assert!(s.phases[name].time_s > 60.0, "{name}: {:?}", s.phases[name]);
    }
    let fuel: f64 = s.phases.values().map(|p| p.fuel_kg).sum();
    assert!((fuel - s.trip_fuel_kg).abs() < 1e-6);
    let time: f64 = s.phases.values().map(|p| p.time_s).sum();
    assert!((time - s.duration_s).abs() < 1e-6);
    // A 1 h 51 min A320 flight burns 4–5 t; cruise dominates.
    assert!(
        (3_800.0..5_000.0).contains(&s.trip_fuel_kg),
        "{}",
        s.trip_fuel_kg
    );
    assert!(s.phases["cruise"].fuel_kg > s.phases["climb"].fuel_kg);
    assert!(
        (16.0..17.5).contains(&s.cruise_mean_lift_to_drag),
        "{}",
        s.cruise_mean_lift_to_drag
    );
    // Flight idle in descent (Section 7) and no fuel on the ground by default.
    let descent_idle = out
        .iter()
        .filter(|o| {
            o.phase == Phase::Descent
                && o.status
                    .model_flags
                    .contains(psmodel::ModelFlags::FLIGHT_IDLE)
        })
        .count();
    assert!(
        descent_idle as u64 * 2 > s.phases["descent"].points,
        "{descent_idle}"
    );
    assert!(out
        .iter()
        .filter(|o| o.phase == Phase::Ground)
        .all(|o| o.fuel_flow_kg_s == 0.0));
    // Memory: about one smoothing window (31 points at 1 Hz, plus half a window ahead).
    assert!(most_buffered < 80, "{most_buffered}");
}

#[test]
fn lto_option_uses_section_8_and_adds_what_is_missing() {
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let r = &a320.record;
    let lto = TrajectoryOptions {
        lto: true,
        ..TrajectoryOptions::default()
    };
    let (out, s, _) = run(SAMPLE, lto);
    // The record starts and ends on the ground: nothing to add.
    assert_eq!(s.lto_added_time_s, 0.0);
    let first_airborne = out.iter().position(|o| o.phase == Phase::TakeOff).unwrap();
    let t0 = out[first_airborne].time_s;
    for o in out.iter().filter(|o| o.phase.is_lto()) {
        let (mode, fraction) = match o.status.kind {
            StatusKind::Lto(m) => (
                m,
                if m == "take_off" {
                    1.0
                } else if m == "climb_out" {
                    0.82
                } else {
                    0.28
                },
            ),
            k => panic!("{k:?} at t={}", o.time_s),
        };
        assert!((o.fuel_flow_kg_s - fraction * r.max_takeoff_fuel_flow_kg_s).abs() < 1e-12);
        if o.phase == Phase::TakeOff {
            assert_eq!(mode == "take_off", o.time_s - t0 < 42.0, "t={}", o.time_s);
        } else {
            assert_eq!(mode, "approach");
        }
    }
    // A record cut to start in the climb above FL 30 and end in the descent above FL 30.
    let lines: Vec<&str> = SAMPLE.lines().collect();
    let cut = [&lines[..1], &lines[1500..5800]].concat().join("\n");
    let (_, s, _) = run(&cut, lto);
    let take_off =
        42.0 * r.max_takeoff_fuel_flow_kg_s + 132.0 * 0.82 * r.max_takeoff_fuel_flow_kg_s;
    let approach = 240.0 * 0.28 * r.max_takeoff_fuel_flow_kg_s;
    assert!(
        (s.lto_added_fuel_kg - take_off - approach).abs() < 1e-9,
        "{}",
        s.lto_added_fuel_kg
    );
    assert!((s.lto_added_time_s - 414.0).abs() < 1e-9);
    assert!((s.phases["take_off"].fuel_kg - take_off).abs() < 1e-9);
    assert!((s.trip_fuel_kg - (s.initial_mass_kg - s.final_mass_kg)).abs() < 1e-9);
}

#[test]
fn envelope_filter_and_taxi_fuel() {
    let (_, plain, _) = run(SAMPLE, TrajectoryOptions::default());
    let filtered_opts = TrajectoryOptions {
        filter_envelope: true,
        ..TrajectoryOptions::default()
    };
    let (out, filtered, _) = run(SAMPLE, filtered_opts);
    assert!(plain.points_outside_envelope > 0);
    assert_eq!(filtered.points_filtered, plain.points_outside_envelope);
    for o in out.iter().filter(|o| o.status.kind == StatusKind::Filtered) {
        assert!(!o.limits.is_empty() && o.mass_kg.is_finite());
    }
    // A dozen bridged seconds change the trip fuel by well under 1 %.
    assert!((filtered.trip_fuel_kg / plain.trip_fuel_kg - 1.0).abs() < 0.01);
    let taxi = TrajectoryOptions {
        taxi_fuel: true,
        ..TrajectoryOptions::default()
    };
    let (_, with_taxi, _) = run(SAMPLE, taxi);
    // ICAO idle, 0.22 kg/s for the A320, over ~700 s of taxi.
    let idle = AircraftDatabase::embedded()
        .get("A320")
        .unwrap()
        .record
        .flight_idle_fuel_flow_kg_s;
    let g = with_taxi.phases["ground"];
    assert!(
        (g.fuel_kg - idle * g.time_s).abs() < 0.05 * idle * g.time_s + 2.0,
        "{g:?}"
    );
    assert!(with_taxi.trip_fuel_kg > plain.trip_fuel_kg + 100.0);
}
