//! Noisy and broken records: every bad row gets its status, is bridged, and the run
//! goes on; the trip fuel stays close to that of the clean record.

use psmodel::trajectory::{
    run_trajectory, BadData, ColumnMap, Phase, PointOutput, Sample, Speed, StatusKind, Summary,
    TrajectoryOptions,
};
use psmodel::AircraftDatabase;

/// A clean cruise-and-descent record, 1 s apart, as CSV lines (header first).
fn clean_lines() -> Vec<String> {
    let mut lines = vec!["time_s,flight_level,mach,note".to_string()];
    for i in 0..=900 {
        let t = i as f64;
        let fl = if t < 400.0 {
            350.0
        } else {
            350.0 - (t - 400.0) * 0.3
        };
        lines.push(format!("{t},{fl},0.78,row{i}"));
    }
    lines
}

fn run_lines(lines: &[String]) -> (Vec<PointOutput>, Summary) {
    let text = lines.join("\n");
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(text.as_bytes());
    let names: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let map = ColumnMap::from_header(&refs).unwrap();
    let samples: Vec<Sample> = reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            map.parse_row(|i| r.get(i))
        })
        .collect();
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    run_trajectory(a320, 64_000.0, samples, TrajectoryOptions::default()).unwrap()
}

fn bridged(o: &PointOutput) -> Option<BadData> {
    match o.status.kind {
        StatusKind::Bridged(b) => Some(b),
        _ => None,
    }
}

#[test]
fn broken_rows_get_statuses_and_are_bridged() {
    let clean = run_lines(&clean_lines());
    assert_eq!(clean.1.points_bridged, 0);
    let mut lines = clean_lines();
    // Line k holds row k-1 (line 0 is the header). Defects, in row order:
    lines[101] = "100,350,NaN,row100".into(); // NaN speed
    lines[151] = "150,,0.78,row150".into(); // empty altitude
    lines[201] = "200,350,78,row200".into(); // Mach in per cent (wrong units)
    lines[251] = "250,35000,0.78,row250".into(); // flight level in feet (wrong units)
    lines[301] = "abc,350,0.78,row300".into(); // unreadable time
    lines[351] = "350,362,0.78,row350".into(); // 1,200-ft spike
    lines[451] = "460,320,0.78,row450".into(); // stamped 9 s ahead (a forward glitch)
    lines[452] = "451,349,0.78,row451".into(); // in order again, but 1,400 ft high
    lines.insert(602, "600,300,0.78,dup".into()); // duplicate of row 600 after it
    lines.drain(702..742); // a 40-s gap (rows 700..739)
    let t800 = lines[800].split(',').next().unwrap().to_string();
    lines[800] = format!("{t800},290"); // a short row (missing fields)
    let broken = run_lines(&lines);
    let (out, s) = &broken;
    assert_eq!(out.len(), lines.len() - 1, "one result per row");
    let status_of = |note: &str| {
        let i = lines.iter().position(|l| l.ends_with(note)).unwrap() - 1;
        bridged(&out[i])
    };
    assert_eq!(status_of(",row100"), Some(BadData::InvalidSpeed));
    assert_eq!(status_of(",row150"), Some(BadData::InvalidAltitude));
    assert_eq!(status_of(",row200"), Some(BadData::InvalidSpeed));
    assert_eq!(status_of(",row250"), Some(BadData::InvalidAltitude));
    assert_eq!(status_of(",row300"), Some(BadData::InvalidTime));
    assert_eq!(status_of(",row350"), Some(BadData::SpikeAltitude));
    assert_eq!(status_of(",row450"), Some(BadData::TimeNotMonotonic));
    assert_eq!(status_of(",row451"), Some(BadData::SpikeAltitude));
    assert_eq!(status_of(",dup"), Some(BadData::DuplicateTime));
    assert_eq!(bridged(&out[799]), Some(BadData::InvalidSpeed), "short row");
    // Each status names the field, its value and the range or the reference.
    let text_of = |note: &str| {
        let i = lines.iter().position(|l| l.ends_with(note)).unwrap() - 1;
        out[i].status.to_string()
    };
    assert_eq!(
        text_of(",row250"),
        "bridged|invalid_altitude:flight_level=35000 (allowed -20..650)"
    );
    assert_eq!(
        text_of(",row200"),
        "bridged|invalid_speed:mach=78 (allowed 0..0.99)"
    );
    assert_eq!(
        text_of(",row100"),
        "bridged|invalid_speed:mach=missing (allowed 0..0.99)"
    );
    assert_eq!(
        text_of(",row450"),
        "bridged|time_not_monotonic:time_s=460 (next point at 451)"
    );
    assert_eq!(
        text_of(",dup"),
        "bridged|duplicate_time:time_s=600 (repeats the previous point)"
    );
    // FL 362 against the line through FL 350 (level until 400 s).
    assert_eq!(
        text_of(",row350"),
        "bridged|spike_altitude:flight_level=362 (local fit 350 ±3)"
    );
    assert!(!text_of(",row350").contains(','));
    // Row 450, stamped 460 between 449 and 451, is the outlier, not the nine rows after
    // it that continue from 449 (row 460 is then no repeat of its time).
    let expected: std::collections::BTreeMap<String, u64> = [
        ("duplicate_time", 1),
        ("invalid_altitude", 2),
        ("invalid_speed", 3),
        ("invalid_time", 1),
        ("spike_altitude", 2),
        ("time_not_monotonic", 1),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), *v))
    .collect();
    assert_eq!(s.bridged_by_reason, expected);
    assert_eq!(s.points_bridged, 10);
    // The point after the gap says so; the gap was integrated across.
    let after = out.iter().find(|o| o.time_s == 740.0).unwrap();
    assert!(
        after.status.after_gap && after.status.kind == StatusKind::Ok,
        "{}",
        after.status
    );
    assert!(s.longest_interval_s >= 41.0);
    // Bridged points get interpolated masses: the mass never rises, fuel never falls.
    for w in out.windows(2) {
        assert!(
            w[1].mass_kg <= w[0].mass_kg + 1e-9,
            "t={} {} {}",
            w[1].time_s,
            w[0].mass_kg,
            w[1].mass_kg
        );
    }
    assert!(out
        .iter()
        .all(|o| o.mass_kg.is_finite() && o.fuel_burned_kg >= 0.0));
    // The bridged record burns what the clean one does, to 0.5 % (the bridged points are
    // 2 % of the record and the flight is smooth around them).
    let rel = broken.1.trip_fuel_kg / clean.1.trip_fuel_kg - 1.0;
    assert!(rel.abs() < 5e-3, "{rel}");
    // A bridged point with a valid time sits on the line between its neighbours' masses.
    let i = 100;
    let m = 0.5 * (out[i - 1].mass_kg + out[i + 1].mass_kg);
    assert!((out[i].mass_kg - m).abs() < 1e-6);
    assert!(out[i].thrust_n.is_nan() && out[i].phase == Phase::Unknown);
}

#[test]
fn a_file_in_the_wrong_units_is_bridged_whole_with_a_warning() {
    let lines: Vec<String> = clean_lines()
        .iter()
        .enumerate()
        .map(|(k, l)| {
            if k == 0 {
                l.clone()
            } else {
                let f: Vec<&str> = l.split(',').collect();
                let fl: f64 = f[1].parse().unwrap();
                format!("{},{},{},{}", f[0], fl * 100.0, f[2], f[3])
            }
        })
        .collect();
    let (out, s) = run_lines(&lines);
    assert_eq!(s.points_bridged, 901);
    assert!(out
        .iter()
        .all(|o| bridged(o) == Some(BadData::InvalidAltitude)));
    assert_eq!(s.trip_fuel_kg, 0.0);
    assert!(
        s.warnings.iter().any(|w| w.contains("units")),
        "{:?}",
        s.warnings
    );
}

#[test]
fn noisy_record_gives_plausible_thrust() {
    // Altitude quantised to 25 ft and Mach to 0.001 with noise, in level cruise: the
    // smoothed derivatives keep the thrust within ±15 % of the steady value at every
    // point, where raw 1-Hz differences are far off.
    let mut x: u64 = 12345;
    let mut noise = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let samples: Vec<Sample> = (0..1200)
        .map(|i| {
            let fl = ((35_000.0 + 20.0 * noise()) / 25.0).round() * 25.0 / 100.0;
            let mach = ((0.78 + 0.003 * noise()) * 1000.0).round() / 1000.0;
            Sample::new(i as f64, fl, Speed::Mach(mach))
        })
        .collect();
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let steady = psmodel::evaluate(
        a320,
        &psmodel::FlightState::steady(64_000.0, 0.78, 350.0),
        &Default::default(),
    )
    .unwrap();
    let run = |w: f64| {
        let o = TrajectoryOptions {
            smoothing_window_s: w,
            ..TrajectoryOptions::default()
        };
        run_trajectory(a320, 64_000.0, samples.clone(), o)
            .unwrap()
            .0
    };
    let worst = |out: &[PointOutput]| {
        out.iter()
            .map(|o| (o.thrust_n / steady.thrust_n - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let smoothed = run(psmodel::trajectory::DEFAULT_SMOOTHING_WINDOW_S);
    assert!(worst(&smoothed) < 0.15, "{}", worst(&smoothed));
    assert!(
        worst(&run(0.0)) > 0.5,
        "raw differences should be unusable: {}",
        worst(&run(0.0))
    );
}
