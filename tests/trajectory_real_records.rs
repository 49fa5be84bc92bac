//! Real ADS-B records as users export them (tests/data/adsb, from the `traffic`
//! package's OpenSky sample; see tests/data/README.md): surface rows without altitude,
//! ground speeds gone stale after touchdown, garbage altitudes, and a ground stop
//! between two flights in one record. The truths need no recorded fuel: the record
//! splits into its two flights, no fuel is burnt on the ground, each flight gives the
//! trip fuel of its hand-cleaned piece (the airborne rows only) within a few per cent,
//! with and without the on-ground column, and injected garbage gets its status.

use psmodel::trajectory::{
    BadData, ColumnMap, FlightProcessor, GroundReason, Phase, PointOutput, StatusKind, Summary,
    TrajectoryOptions,
};
use psmodel::AircraftDatabase;

const RECORDS: [&str; 3] = [
    "ezy_orly_turnaround.csv.gz",
    "tvf_orly_turnaround.csv.gz",
    "vlg_orly_turnaround.csv.gz",
];

/// The CSV text of an excerpt (gzip, decompressed by the system's gzip).
fn record(name: &str) -> String {
    let path = format!("{}/tests/data/adsb/{name}", env!("CARGO_MANIFEST_DIR"));
    let out = std::process::Command::new("gzip")
        .args(["-dc", &path])
        .output()
        .expect("gzip");
    assert!(out.status.success(), "gzip -dc {path}");
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.len() > 100_000, "{name}: {} bytes", text.len());
    text
}

/// Header and rows, optionally without some columns.
fn table(text: &str, drop: &[&str]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !drop.contains(&header[i].as_str()))
        .collect();
    let rows = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            keep.iter().map(|&i| rec[i].to_string()).collect()
        })
        .collect();
    (keep.iter().map(|&i| header[i].clone()).collect(), rows)
}

fn run(header: &[String], rows: &[Vec<String>]) -> (Vec<PointOutput>, Summary) {
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    let map = ColumnMap::from_header(&names).unwrap();
    let mut p: FlightProcessor<()> =
        FlightProcessor::new(a320, 0.8 * a320.mtom_kg, TrajectoryOptions::default()).unwrap();
    let mut out = Vec::new();
    for row in rows {
        p.push(map.parse_row(|i| row.get(i).map(String::as_str)), ());
        while let Some((o, ())) = p.next_output() {
            out.push(o);
        }
    }
    p.finish();
    while let Some((o, ())) = p.next_output() {
        out.push(o);
    }
    assert_eq!(out.len(), rows.len(), "one output row per input row");
    (out, p.summary().clone())
}

/// The pieces an analyst keeps: the airborne rows before the first on-ground row (the
/// arrival) and after the last one (the departure), each a record of its own.
fn hand_cleaned(header: &[String], rows: &[Vec<String>]) -> [Vec<Vec<String>>; 2] {
    let flag = header.iter().position(|h| h == "onground").unwrap();
    let first = rows.iter().position(|r| r[flag] == "True").unwrap();
    let last = rows.iter().rposition(|r| r[flag] == "True").unwrap();
    [rows[..first].to_vec(), rows[last + 1..].to_vec()]
}

#[test]
fn each_record_is_two_flights_with_the_fuel_of_its_cleaned_pieces() {
    for name in RECORDS {
        let text = record(name);
        let (header, rows) = table(&text, &[]);
        let pieces = hand_cleaned(&header, &rows);
        let clean: Vec<f64> = pieces
            .iter()
            .map(|p| {
                let (_, s) = run(&header, p);
                assert_eq!(s.flights.len(), 1, "{name}: a clean piece is one flight");
                s.trip_fuel_kg
            })
            .collect();
        for drop in [&[][..], &["onground"][..]] {
            let (h, r) = table(&text, drop);
            let (out, s) = run(&h, &r);
            assert_eq!(
                s.flights.len(),
                2,
                "{name} without {drop:?}: {:#?}",
                s.flights
            );
            let total: f64 = s.flights.iter().map(|f| f.trip_fuel_kg).sum();
            assert!((total - s.trip_fuel_kg).abs() < 1e-9);
            for (f, c) in s.flights.iter().zip(&clean) {
                let off = (f.trip_fuel_kg - c) / c;
                println!(
                    "{name} without {drop:?} flight {}: raw {:.1} kg, cleaned {c:.1} kg ({:+.2} %)",
                    f.flight,
                    f.trip_fuel_kg,
                    100.0 * off
                );
                assert!(
                    off.abs() < 0.03,
                    "{name} {drop:?} flight {}: {off}",
                    f.flight
                );
                // Each flight starts at the given mass and its phases add up to its trip.
                assert_eq!(f.initial_mass_kg, s.initial_mass_kg);
                let phases: f64 = f.phases.values().map(|p| p.fuel_kg).sum();
                assert!(
                    (phases - f.trip_fuel_kg).abs() < 1e-6,
                    "{phases} {}",
                    f.trip_fuel_kg
                );
            }
            // No fuel on the ground: flight 1's mass does not change after its
            // touchdown (the first ground row after its last airborne one).
            let one: Vec<&PointOutput> = out.iter().filter(|o| o.flight == 1).collect();
            let last_air = one
                .iter()
                .rposition(|o| !matches!(o.phase, Phase::Ground | Phase::Unknown))
                .unwrap();
            let after: Vec<f64> = one[last_air + 1..]
                .iter()
                .filter(|o| o.phase == Phase::Ground)
                .map(|o| o.mass_kg)
                .collect();
            assert!(after.len() > 600, "{name}: {} ground rows", after.len());
            assert!(
                after.iter().all(|m| *m == after[0]),
                "{name}: fuel on the ground"
            );
            // Nothing on the ground but half of the touchdown's and the roll's first
            // intervals.
            assert!(s.phases["ground"].fuel_kg < 2.0, "{:?}", s.phases);
            // Flight 2 starts at the departure with the initial mass again (less the
            // interval from the last ground row).
            let two = out.iter().find(|o| o.flight == 2).unwrap();
            assert!(two.status.new_flight && two.phase != Phase::Ground);
            assert!(s.initial_mass_kg - two.mass_kg < 3.0, "{}", two.mass_kg);
            // Surface rows are ground rows, not bridged as flight.
            let no_altitude = s.ground_by_reason.get("ground_no_altitude").copied();
            let flagged = s.ground_by_reason.get("on_ground_flag").copied();
            if drop.is_empty() {
                assert!(
                    flagged.unwrap_or(0) > 900,
                    "{name}: {:?}",
                    s.ground_by_reason
                );
            } else {
                assert!(
                    no_altitude.unwrap_or(0) > 900,
                    "{name}: {:?}",
                    s.ground_by_reason
                );
            }
            assert!(
                s.points_bridged * 20 < s.points,
                "{name} {drop:?}: {:?}",
                s.bridged_by_reason
            );
        }
    }
}

#[test]
fn stale_speed_after_touchdown_is_ground() {
    // EJU53MF: after the touchdown at Orly the export repeats 102 kt (52 m/s, above the
    // 50 m/s ground limit) for 8 minutes, in rows with and without an altitude.
    let (h, r) = table(&record(RECORDS[0]), &["onground"]);
    let (out, s) = run(&h, &r);
    let stale = s.ground_by_reason.get("stale_speed").copied().unwrap_or(0);
    assert!(stale >= 30, "{:?}", s.ground_by_reason);
    let gs = h.iter().position(|c| c == "groundspeed").unwrap();
    let alt = h.iter().position(|c| c == "altitude").unwrap();
    // Every row at 102 kt after the touchdown with an altitude is ground, not approach.
    let touchdown = r.iter().position(|row| row[alt].is_empty()).unwrap();
    for (o, row) in out.iter().zip(&r).skip(touchdown) {
        if row[gs] == "102.0" && !row[alt].is_empty() && o.flight == 1 {
            assert!(
                o.status.kind == StatusKind::Ground
                    || matches!(o.status.kind, StatusKind::Bridged(_)),
                "t = {}: {}",
                o.time_s,
                o.status
            );
            if o.status.kind == StatusKind::Ground {
                assert_eq!(o.status.ground, Some(GroundReason::StaleSpeed));
            }
        }
    }
}

#[test]
fn injected_garbage_gets_its_status_and_changes_nothing() {
    // Bursts of 1 to 10 rows at 27,000-35,000 ft among the surface rows and in the
    // descent of the flagless record: each row `altitude_burst`, the trip fuel as
    // without them (within the bridging of a few seconds of descent).
    let (h, r) = table(&record(RECORDS[0]), &["onground"]);
    let alt = h.iter().position(|c| c == "altitude").unwrap();
    let (_, base) = run(&h, &r);
    let mut dirty = r.clone();
    let mut marked = Vec::new();
    let mut surface = Vec::new();
    for len in 1..=10 {
        // In the descent (rows 0-600, the 10 minutes before the touchdown) and among
        // the surface rows after it.
        for (at, list) in [(20 + 55 * len, &mut marked), (700 + 60 * len, &mut surface)] {
            for k in 0..len {
                dirty[at + k][alt] = if k % 2 == 0 { "35000.0" } else { "27000.0" }.into();
                list.push(at + k);
            }
        }
    }
    let (out, s) = run(&h, &dirty);
    for &i in &marked {
        assert_eq!(
            out[i].status.kind,
            StatusKind::Bridged(BadData::AltitudeBurst),
            "row {i}: {}",
            out[i].status
        );
    }
    // Among surface rows without an altitude the trusted one may be minutes old, so a
    // burst can be within reach: such a row is still on the ground (a stale speed) or
    // bridged, never flown.
    for &i in &surface {
        assert!(
            matches!(
                out[i].status.kind,
                StatusKind::Ground | StatusKind::Bridged(_)
            ),
            "row {i}: {}",
            out[i].status
        );
    }
    assert_eq!(s.flights.len(), 2);
    let off = (s.trip_fuel_kg - base.trip_fuel_kg) / base.trip_fuel_kg;
    assert!(
        off.abs() < 0.01,
        "{} vs {}",
        s.trip_fuel_kg,
        base.trip_fuel_kg
    );
    // The 105,000 ft row of VLG8030's approach is bad data (beyond FL 650).
    let (h, r) = table(&record(RECORDS[2]), &[]);
    let alt = h.iter().position(|c| c == "altitude").unwrap();
    let (out, _) = run(&h, &r);
    let i = r.iter().position(|row| row[alt] == "105000.0").unwrap();
    assert_eq!(
        out[i].status.kind,
        StatusKind::Bridged(BadData::InvalidAltitude)
    );
}
