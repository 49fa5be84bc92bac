//! `psmodel flight` and `psmodel envelope` end to end: output files checked column by
//! column.

use std::collections::HashMap;
use std::path::PathBuf;
use std::process::Command;

const OUTPUT_COLUMNS: [&str; 15] = [
    "mach",
    "true_airspeed_m_s",
    "rate_of_climb_m_s",
    "lift_coefficient",
    "drag_coefficient",
    "lift_to_drag",
    "thrust_n",
    "overall_efficiency_in_service",
    "fuel_flow_kg_s",
    "mass_kg",
    "fuel_burned_kg",
    "flight",
    "phase",
    "limits",
    "status",
];

fn psmodel() -> Command {
    Command::new(env!("CARGO_BIN_EXE_psmodel"))
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("psmodel-cli-flight-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn fixture() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data/flight_excerpt.csv")
}

#[test]
fn default_run_prints_the_sample_summary() {
    let out = psmodel().arg("flight").output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "Flight summary (A320)",
        "trip fuel",
        "cruise",
        "descent",
        "bridged: duplicate_time 1",
        "3 bridged, 0 filtered (12 outside the envelope, 0 spike_unchecked)",
    ] {
        assert!(text.contains(needle), "{needle} missing in\n{text}");
    }
    // The cruise line reports ~2,390 kg/h (published range 2,200–2,700 kg/h).
    let line = text.lines().find(|l| l.contains("cruise means")).unwrap();
    let kg_h: f64 = line
        .split("fuel flow ")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((2200.0..2700.0).contains(&kg_h), "{line}");
}

#[test]
fn the_summary_table_counts_the_rows_not_spike_checked() {
    // Cruise sampled every 5 min: no row has the neighbours for the spike test. The
    // table shows the count the JSON has.
    let dir = temp_dir("unchecked");
    let (record, json_path) = (dir.join("coarse.csv"), dir.join("summary.json"));
    let mut text = String::from("time_s,flight_level,mach\n");
    for k in 0..=24 {
        text.push_str(&format!("{},350,0.78\n", 300 * k));
    }
    std::fs::write(&record, text).unwrap();
    let out = psmodel()
        .args(["flight", record.to_str().unwrap(), "--aircraft", "A320"])
        .args(["--initial-mass-kg", "66000", "--summary-json"])
        .arg(&json_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8(out.stdout).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    assert_eq!(json["points_spike_unchecked"], 25);
    assert!(
        table.contains(
            "points: 25 in total, 25 computed, 0 LTO, 0 ground, 0 bridged, 0 filtered \
             (0 outside the envelope, 25 spike_unchecked)"
        ),
        "{table}"
    );
    assert!(
        table.contains("warning: 25 points could not be checked for spikes"),
        "{table}"
    );
}

#[test]
fn output_csv_summary_json_and_plot() {
    let dir = temp_dir("files");
    let (csv_path, json_path, svg_path) = (
        dir.join("points.csv"),
        dir.join("summary.json"),
        dir.join("profile.svg"),
    );
    let out = psmodel()
        .args([
            "flight",
            fixture().to_str().unwrap(),
            "--aircraft",
            "A320",
            "--initial-mass-kg",
            "70000",
        ])
        .args([
            "-o",
            csv_path.to_str().unwrap(),
            "--summary-json",
            json_path.to_str().unwrap(),
        ])
        .args(["--plot", svg_path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    // Header: the input's own columns, then the 15 output columns.
    let input_text = std::fs::read_to_string(fixture()).unwrap();
    let mut input = csv::Reader::from_reader(input_text.as_bytes());
    let in_header: Vec<String> = input.headers().unwrap().iter().map(String::from).collect();
    let mut output = csv::Reader::from_path(&csv_path).unwrap();
    let out_header: Vec<String> = output.headers().unwrap().iter().map(String::from).collect();
    let n_in = in_header.len();
    assert_eq!(&out_header[..n_in], &in_header[..]);
    assert_eq!(&out_header[n_in..], &OUTPUT_COLUMNS.map(String::from)[..]);
    let col = |name: &str| n_in + OUTPUT_COLUMNS.iter().position(|c| *c == name).unwrap();

    let in_rows: Vec<csv::StringRecord> = input.records().map(Result::unwrap).collect();
    let out_rows: Vec<csv::StringRecord> = output.records().map(Result::unwrap).collect();
    assert_eq!(in_rows.len(), 1400);
    assert_eq!(
        out_rows.len(),
        in_rows.len(),
        "one output row per input row"
    );
    let num = |r: &csv::StringRecord, name: &str| -> f64 {
        let s = &r[col(name)];
        if s.is_empty() {
            f64::NAN
        } else {
            s.parse().unwrap_or_else(|_| panic!("{name} = {s}"))
        }
    };
    let phases = [
        "ground", "take_off", "climb", "cruise", "descent", "approach", "unknown",
    ];
    let mut prev_mass = 70_000.0;
    let mut statuses: HashMap<String, usize> = HashMap::new();
    for (i, (a, b)) in in_rows.iter().zip(&out_rows).enumerate() {
        // Input columns carried through untouched (callsign included), in order.
        for k in 0..n_in {
            assert_eq!(&a[k], &b[k], "row {i} column {}", in_header[k]);
        }
        let mass = num(b, "mass_kg");
        let burned = num(b, "fuel_burned_kg");
        assert!(mass <= prev_mass + 1e-9, "row {i}: mass rises");
        assert!((70_000.0 - mass - burned).abs() < 1e-6, "row {i}");
        prev_mass = mass;
        assert!(
            phases.contains(&&b[col("phase")]),
            "row {i}: {}",
            &b[col("phase")]
        );
        let status = &b[col("status")];
        *statuses
            .entry(status.split('|').next().unwrap().to_string())
            .or_default() += 1;
        let ff = num(b, "fuel_flow_kg_s");
        match status.split('|').next().unwrap() {
            "ok" => {
                // Eq. (1): η_o = F V / (ṁ LCV) with the in-service efficiency.
                let (f, v, eta) = (
                    num(b, "thrust_n"),
                    num(b, "true_airspeed_m_s"),
                    num(b, "overall_efficiency_in_service"),
                );
                if f > 0.0 && !status.contains("flight_idle") {
                    assert!((f * v / (ff * 43.13e6) / eta - 1.0).abs() < 1e-9, "row {i}");
                }
                let (cl, cd, ld) = (
                    num(b, "lift_coefficient"),
                    num(b, "drag_coefficient"),
                    num(b, "lift_to_drag"),
                );
                assert!((cl / cd / ld - 1.0).abs() < 1e-9, "row {i}");
                let mach: f64 = a[4].parse().unwrap();
                assert!(
                    (num(b, "mach") - mach).abs() < 1e-12,
                    "row {i}: Mach column used"
                );
            }
            "ground" => assert_eq!(ff, 0.0),
            // The take-off roll below 50 m/s: Section 8 take-off fuel flow (A320 2.15 kg/s).
            "lto" => {
                assert_eq!(status, "lto|take_off", "row {i}");
                assert_eq!(&b[col("phase")], "take_off", "row {i}");
                assert_eq!(ff, 2.15, "row {i}");
            }
            "bridged" => assert!(num(b, "thrust_n").is_nan() && mass.is_finite()),
            other => panic!("row {i}: unexpected status {other}"),
        }
    }
    // The emptied altitude and the sample's duplicated row are the two bridged points.
    assert_eq!(statuses["bridged"], 2, "{statuses:?}");
    assert_eq!(
        &out_rows[700][col("status")],
        "bridged|invalid_altitude:flight_level=missing (allowed -20..650)"
    );
    // Brake release to 97 kt: about 22 s of take-off roll.
    assert!((20..25).contains(&statuses["lto"]), "{statuses:?}");

    // Summary JSON: the required keys, and the numbers agree with the CSV.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    for key in [
        "trip_fuel_kg",
        "final_mass_kg",
        "duration_s",
        "points",
        "points_bridged",
        "points_filtered",
        "phases",
    ] {
        assert!(json.get(key).is_some(), "{key} missing");
    }
    let trip = json["trip_fuel_kg"].as_f64().unwrap();
    assert!((trip - num(out_rows.last().unwrap(), "fuel_burned_kg")).abs() < 1e-6);
    assert!((json["final_mass_kg"].as_f64().unwrap() + trip - 70_000.0).abs() < 1e-6);
    assert_eq!(json["points"].as_u64().unwrap(), 1400);
    assert_eq!(json["points_bridged"].as_u64().unwrap(), 2);
    let phase_fuel: f64 = json["phases"]
        .as_object()
        .unwrap()
        .values()
        .map(|p| p["fuel_kg"].as_f64().unwrap())
        .sum();
    let phase_time: f64 = json["phases"]
        .as_object()
        .unwrap()
        .values()
        .map(|p| p["time_s"].as_f64().unwrap())
        .sum();
    assert!((phase_fuel - trip).abs() < 1e-6);
    assert!((phase_time - json["duration_s"].as_f64().unwrap()).abs() < 1e-6);
    // 23 minutes of taxi, take-off and climb at 70 t: 1.2–2 t.
    assert!((1_200.0..2_000.0).contains(&trip), "{trip}");

    let svg = std::fs::read_to_string(&svg_path).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("flight level") && svg.contains("fuel flow"));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn mass_fraction_and_options() {
    let out = psmodel()
        .args([
            "flight",
            fixture().to_str().unwrap(),
            "--aircraft",
            "A320",
            "--initial-mass-fraction",
            "0.95",
        ])
        .args(["--lto", "--smoothing-s", "20"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    // 0.95 MTOM of the A320 (Eq. 49: 73.5 t) is 69.9 t.
    let line = text.lines().find(|l| l.contains("initial mass")).unwrap();
    let m: f64 = line.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert!((69_000.0..71_000.0).contains(&m), "{line}");
    // The excerpt starts on the ground and ends in the climb: no part of the LTO cycle
    // is added (an approach only after a record that ends descending).
    assert!(!text.contains("LTO added"), "{text}");
    assert!(text.contains("take_off"), "{text}");
}

#[test]
fn whole_file_problems_are_clear_errors() {
    let dir = temp_dir("errors");
    let bad = dir.join("no_altitude.csv");
    std::fs::write(&bad, "time_s,mach\n0,0.78\n1,0.78\n").unwrap();
    let out = psmodel()
        .args([
            "flight",
            bad.to_str().unwrap(),
            "--aircraft",
            "A320",
            "--initial-mass-kg",
            "65000",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no altitude column") && err.contains("pressure_altitude_ft"),
        "{err}"
    );
    let out = psmodel()
        .args(["flight", bad.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("--aircraft is required"));
    let out = psmodel()
        .args(["flight", fixture().to_str().unwrap(), "--aircraft", "A320"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("--initial-mass-kg"));
    let out = psmodel()
        .args([
            "flight",
            fixture().to_str().unwrap(),
            "--aircraft",
            "A320",
            "--initial-mass-kg",
            "-5",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn envelope_chart() {
    let dir = temp_dir("envelope");
    let svg = dir.join("env.svg");
    let out = psmodel()
        .args([
            "envelope",
            "--aircraft",
            "A320",
            "--mass-fraction",
            "0.9",
            "--isa-deviation-k",
            "20",
            "-o",
            svg.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    for needle in [
        "manoeuvre boundary",
        "service ceiling",
        "cabin-pressure limit",
        "MMO",
        "250 kt",
        "design optimum",
        "ISA+20",
    ] {
        assert!(text.contains(needle), "{needle}");
    }
    let out = psmodel()
        .args([
            "envelope",
            "--aircraft",
            "A320",
            "-o",
            svg.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("--mass-fraction"));
    std::fs::remove_dir_all(dir).ok();
}
