//! `psmodel fleet` on real ADS-B data: the three OpenSky records of tests/data/adsb
//! (traffic's quickstart sample, MIT; see tests/data/README.md) interleaved in time in
//! one file (`paris_interleaved.csv.gz` and its Parquet twin, written by
//! `tests/data/adsb/interleave.py`): three aircraft, each arriving at Orly and leaving
//! again under a new callsign, with the designators A320 (modelled), A19N (a synonym)
//! and ZZZZ (unknown) assigned for the test.

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

fn adsb(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data/adsb")
        .join(name)
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("psmodel-cli-fleet-adsb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn gunzip(path: &Path) -> String {
    let mut text = String::new();
    flate2::read::GzDecoder::new(std::fs::File::open(path).unwrap())
        .read_to_string(&mut text)
        .unwrap();
    text
}

/// The interleaved file as plain CSV (in the temporary directory). Written under a name
/// of its own, then renamed into place: the tests run in parallel, and one test's run
/// must never read the file while another test rewrites it.
fn plain_csv() -> PathBuf {
    let path = tmp("paris_interleaved.csv");
    let own = tmp(&format!(
        "paris_interleaved-{:?}.csv",
        std::thread::current().id()
    ));
    std::fs::write(&own, gunzip(&adsb("paris_interleaved.csv.gz"))).unwrap();
    std::fs::rename(&own, &path).unwrap();
    path
}

fn psmodel(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_psmodel"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "psmodel {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Runs `psmodel fleet` on `input` and returns (flights CSV, points CSV).
fn fleet(input: &Path, extra: &[&str], tag: &str) -> (String, String) {
    let (flights, points) = (
        tmp(&format!("{tag}-flights.csv")),
        tmp(&format!("{tag}-points.csv")),
    );
    let mut args = vec![
        "fleet",
        input.to_str().unwrap(),
        "-o",
        flights.to_str().unwrap(),
        "--points",
        points.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    psmodel(&args);
    (
        std::fs::read_to_string(flights).unwrap(),
        std::fs::read_to_string(points).unwrap(),
    )
}

/// A CSV table as (header → value) maps.
fn rows(csv_text: &str) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_reader(csv_text.as_bytes());
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            h.iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, column: &str) -> f64 {
    row[column]
        .parse()
        .unwrap_or_else(|_| panic!("{column}: {row:?}"))
}

/// The rows of the interleaved file for which `keep(icao24, callsign)`, as a CSV file
/// for `psmodel flight`.
fn record(keep: impl Fn(&str, &str) -> bool, tag: &str) -> PathBuf {
    let text = gunzip(&adsb("paris_interleaved.csv.gz"));
    let mut lines = text.lines();
    let mut out = String::from(lines.next().unwrap());
    out.push('\n');
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        if keep(cells[1], cells[2]) {
            out.push_str(line);
            out.push('\n');
        }
    }
    let path = tmp(&format!("{tag}.csv"));
    std::fs::write(&path, out).unwrap();
    path
}

/// `psmodel flight` on a file: its summary JSON and its points table.
fn flight(path: &Path, mass: &[&str], tag: &str) -> (serde_json::Value, String) {
    let (json, points) = (tmp(&format!("{tag}.json")), tmp(&format!("{tag}-out.csv")));
    let mut args = vec![
        "flight",
        path.to_str().unwrap(),
        "--aircraft",
        "A320",
        "--summary-json",
        json.to_str().unwrap(),
        "-o",
        points.to_str().unwrap(),
    ];
    args.extend_from_slice(mass);
    psmodel(&args);
    (
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap(),
        std::fs::read_to_string(points).unwrap(),
    )
}

#[test]
fn interleaved_real_records_are_typed_and_computed_like_psmodel_flight() {
    let (flights, points) = fleet(
        &plain_csv(),
        &["--initial-mass-fraction", "0.8", "--threads", "2"],
        "typed",
    );
    let f = rows(&flights);
    // Six records by icao24 + callsign: each aircraft's arrival and departure.
    let by = |callsign: &str| {
        let found: Vec<_> = f.iter().filter(|r| r["callsign"] == callsign).collect();
        assert_eq!(found.len(), 1, "{callsign}: {flights}");
        found[0]
    };
    assert_eq!(f.len(), 6, "{flights}");
    for (callsign, aircraft, resolution, status) in [
        ("EJU53MF", "A320", "modelled", "computed"),
        ("EJU141K", "A320", "modelled", "computed"),
        ("VLG8030", "A20N", "synonym", "computed"),
        ("VLG8031", "A20N", "synonym", "computed"),
        ("TVF78YY", "", "unknown_type", "unknown_type"),
        ("TVF54HX", "", "unknown_type", "unknown_type"),
    ] {
        let r = by(callsign);
        assert_eq!(
            (
                r["aircraft"].as_str(),
                r["type_resolution"].as_str(),
                r["status"].as_str()
            ),
            (aircraft, resolution, status),
            "{r:?}"
        );
    }
    // Every input row is counted once, in the flight of its key.
    let total: f64 = f.iter().map(|r| num(r, "points")).sum();
    assert_eq!(total, 7040.0);
    assert_eq!(num(by("EJU53MF"), "points"), 1421.0);
    assert_eq!(num(by("TVF54HX"), "points"), 1035.0);
    // Emissions are fuel × index (the documented defaults), to the last bit.
    for r in f.iter().filter(|r| r["status"] == "computed") {
        let fuel = num(r, "trip_fuel_kg");
        assert!(fuel > 100.0, "{r:?}");
        assert_eq!(num(r, "co2_kg"), 3.16 * fuel);
        assert_eq!(num(r, "h2o_kg"), 1.23 * fuel);
        // SO₂: 600 ppm of sulphur by mass, all oxidised (64.06 / 32.06 kg per kg).
        assert_eq!(num(r, "so2_kg"), 600e-6 * 64.06 / 32.06 * fuel);
        // A departure to cruise from Orly or an arrival from it: 100–600 km in the
        // excerpt, which starts or ends 10 minutes from the ground.
        let d = num(r, "distance_km");
        assert!((50.0..600.0).contains(&d), "{r:?}");
    }
    // The departure of 4400ec through `psmodel flight` alone: the same fuel, the same
    // counts and the same point results.
    let alone = record(|icao, cs| icao == "4400ec" && cs == "EJU141K", "eju141k");
    let (summary, alone_points) = flight(&alone, &["--initial-mass-fraction", "0.8"], "eju141k");
    let r = by("EJU141K");
    assert_eq!(
        num(r, "trip_fuel_kg"),
        summary["trip_fuel_kg"].as_f64().unwrap()
    );
    assert_eq!(num(r, "points"), summary["points"].as_f64().unwrap());
    assert_eq!(
        num(r, "points_computed"),
        summary["points_computed"].as_f64().unwrap()
    );
    assert_eq!(
        num(r, "initial_mass_kg"),
        summary["initial_mass_kg"].as_f64().unwrap()
    );
    let fleet_points: Vec<_> = rows(&points)
        .into_iter()
        .filter(|p| p["callsign"] == "EJU141K")
        .collect();
    let alone_points = rows(&alone_points);
    assert_eq!(fleet_points.len(), alone_points.len());
    for (a, b) in fleet_points.iter().zip(&alone_points) {
        for c in ["fuel_flow_kg_s", "mass_kg", "thrust_n", "status", "phase"] {
            assert_eq!(a[c], b[c], "{c}: {a:?} vs {b:?}");
        }
    }
}

#[test]
fn csv_gzip_and_parquet_of_real_records_give_the_same_bytes_with_any_thread_count() {
    let csv = plain_csv();
    let opts = |threads: &'static str| ["--initial-mass-fraction", "0.8", "--threads", threads];
    let (f1, p1) = fleet(&csv, &opts("1"), "bytes-1");
    let (f2, p2) = fleet(&csv, &opts("2"), "bytes-2");
    assert_eq!(f1, f2);
    assert_eq!(p1, p2);
    let (fg, pg) = fleet(&adsb("paris_interleaved.csv.gz"), &opts("2"), "bytes-gz");
    assert_eq!(f1, fg);
    assert_eq!(p1, pg);
    let (fp, pp) = fleet(&adsb("paris_interleaved.parquet"), &opts("2"), "bytes-pq");
    assert_eq!(f1, fp);
    assert_eq!(p1, pp);
    // Points of the computed flights only (four of the six: the ZZZZ pair is skipped).
    assert_eq!(p1.lines().count() - 1, 1421 + 1081 + 981 + 1287);
}

#[test]
fn a_record_split_at_its_ground_stop_gives_one_row_per_flight() {
    // Keyed by icao24 alone, each aircraft's record holds its arrival, the turnaround
    // and its departure: the trajectory processing splits it at the ground stop.
    let csv = plain_csv();
    let (flights, points) = fleet(
        &csv,
        &["--flight-id", "icao24", "--initial-mass-fraction", "0.8"],
        "split",
    );
    let f = rows(&flights);
    let ezy: Vec<_> = f.iter().filter(|r| r["icao24"] == "4400ec").collect();
    assert_eq!(ezy.len(), 2, "{flights}");
    assert_eq!(
        (ezy[0]["flight"].as_str(), ezy[1]["flight"].as_str()),
        ("1", "2")
    );
    // The same flights as `psmodel flight` finds in the record, number for number.
    let whole = record(|icao, _| icao == "4400ec", "ezy-whole");
    let (summary, flight_points) = flight(&whole, &["--initial-mass-fraction", "0.8"], "ezy-whole");
    let list = summary["flights"].as_array().unwrap();
    assert_eq!(list.len(), 2);
    for (row, s) in ezy.iter().zip(list) {
        assert_eq!(
            num(row, "trip_fuel_kg"),
            s["trip_fuel_kg"].as_f64().unwrap()
        );
        assert_eq!(num(row, "points"), s["points"].as_f64().unwrap());
        assert_eq!(
            num(row, "points_computed"),
            s["points_computed"].as_f64().unwrap()
        );
        assert_eq!(num(row, "co2_kg"), 3.16 * num(row, "trip_fuel_kg"));
    }
    // The callsigns change on the ground: the arrival is mostly EJU53MF's rows.
    assert_eq!(num(ezy[0], "points") + num(ezy[1], "points"), 2502.0);
    // The synonym-typed aircraft splits the same way; the 95-minute silence of 39cea8
    // on the ground is longer than --silence-s (1 h): two records already.
    assert_eq!(f.iter().filter(|r| r["icao24"] == "345359").count(), 2);
    assert_eq!(f.iter().filter(|r| r["icao24"] == "39cea8").count(), 2);
    assert_eq!(f.len(), 6);
    // The points carry their flight number.
    let p = rows(&points);
    let fp = rows(&flight_points);
    let ezy_points: Vec<_> = p.iter().filter(|r| r["icao24"] == "4400ec").collect();
    assert_eq!(ezy_points.len(), fp.len());
    for (a, b) in ezy_points.iter().zip(&fp) {
        assert_eq!(a["flight"], b["flight"]);
    }

    // With the estimate, each flight gets its own take-off mass from its own rows: the
    // same as `psmodel flight` on those rows alone from that mass.
    let (flights, _) = fleet(
        &csv,
        &["--flight-id", "icao24", "--threads", "2"],
        "split-est",
    );
    let f = rows(&flights);
    let ezy: Vec<_> = f.iter().filter(|r| r["icao24"] == "4400ec").collect();
    assert_eq!(ezy.len(), 2, "{flights}");
    let (m1, m2) = (
        num(ezy[0], "initial_mass_kg"),
        num(ezy[1], "initial_mass_kg"),
    );
    assert!(m1 != m2, "{m1} {m2}");
    let whole_text = std::fs::read_to_string(&whole).unwrap();
    let lines: Vec<&str> = whole_text.lines().collect();
    for (k, row) in ezy.iter().enumerate() {
        assert!(row["mass_source"].starts_with("estimate"), "{row:?}");
        let number = (k + 1).to_string();
        let mut text = format!("{}\n", lines[0]);
        for (line, p) in lines[1..].iter().zip(&fp) {
            if p["flight"] == number {
                text.push_str(line);
                text.push('\n');
            }
        }
        let path = tmp(&format!("ezy-flight-{number}.csv"));
        std::fs::write(&path, text).unwrap();
        let mass = row["initial_mass_kg"].clone();
        let (s, _) = flight(
            &path,
            &["--initial-mass-kg", &mass],
            &format!("ezy-{number}"),
        );
        assert_eq!(
            num(row, "trip_fuel_kg"),
            s["trip_fuel_kg"].as_f64().unwrap()
        );
        assert_eq!(num(row, "points"), s["points"].as_f64().unwrap());
    }
}
