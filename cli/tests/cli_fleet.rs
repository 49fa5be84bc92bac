//! `psmodel fleet` end to end: interleaved rows of four aircraft (tests/data/fleet_sample.*,
//! made by tools/make_fleet_sample.py from the sample flight), as CSV, gzip and Parquet,
//! with one and two worker threads.

use std::path::{Path, PathBuf};
use std::process::Command;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data")
        .join(name)
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("psmodel-cli-fleet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Runs `psmodel fleet` and returns (flights CSV, points CSV, inventory JSON).
fn fleet(input: &Path, extra: &[&str], tag: &str) -> (String, String, serde_json::Value) {
    let (flights, points, json) = (
        tmp(&format!("{tag}-flights.csv")),
        tmp(&format!("{tag}-points.csv")),
        tmp(&format!("{tag}-inventory.json")),
    );
    let out = Command::new(env!("CARGO_BIN_EXE_psmodel"))
        .arg("fleet")
        .arg(input)
        .args(["-o", flights.to_str().unwrap()])
        .args(["--points", points.to_str().unwrap()])
        .args(["--summary-json", json.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        std::fs::read_to_string(flights).unwrap(),
        std::fs::read_to_string(points).unwrap(),
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap(),
    )
}

/// The flights table as (header → value) maps.
fn rows(csv_text: &str) -> Vec<std::collections::HashMap<String, String>> {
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

fn gzip(path: &Path) -> PathBuf {
    use std::io::Write;
    let out = tmp("fleet_sample.csv.gz");
    let mut e = flate2::write::GzEncoder::new(
        std::fs::File::create(&out).unwrap(),
        flate2::Compression::default(),
    );
    e.write_all(&std::fs::read(path).unwrap()).unwrap();
    e.finish().unwrap();
    out
}

#[test]
fn flights_are_told_apart_typed_and_computed_like_psmodel_flight() {
    let (flights, points, inventory) = fleet(
        &data("fleet_sample.csv"),
        &["--initial-mass-fraction", "0.8", "--threads", "1"],
        "csv",
    );
    let f = rows(&flights);
    assert_eq!(f.len(), 4, "{flights}");
    let by = |icao24: &str| f.iter().find(|r| r["icao24"] == icao24).unwrap();
    let a320 = by("3c6444");
    assert_eq!(
        (a320["aircraft"].as_str(), a320["type_resolution"].as_str()),
        ("A320", "modelled")
    );
    assert_eq!(a320["status"], "computed");
    assert_eq!(a320["flight_id"], "3c6444-DLH4AB");
    let neo = by("4ca7b3");
    assert_eq!(
        (neo["typecode"].as_str(), neo["aircraft"].as_str()),
        ("A19N", "A20N")
    );
    assert_eq!(neo["type_resolution"], "synonym");
    assert_eq!(by("39856a")["status"], "not_modelled");
    assert!(by("39856a")["reason"].contains("turboprop"));
    assert_eq!(by("400a1f")["status"], "unknown_type");
    // Emissions are fuel × index.
    let fuel: f64 = a320["trip_fuel_kg"].parse().unwrap();
    let co2: f64 = a320["co2_kg"].parse().unwrap();
    assert_eq!(co2, 3.16 * fuel);
    // The same flight through `psmodel flight`: same trip fuel.
    let alone = tmp("a320-alone.csv");
    let mut w = csv::Writer::from_path(&alone).unwrap();
    let mut r = csv::Reader::from_path(data("fleet_sample.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    w.write_record(h.iter().skip(3)).unwrap();
    for rec in r.records() {
        let rec = rec.unwrap();
        if &rec[0] == "3c6444" {
            w.write_record(rec.iter().skip(3)).unwrap();
        }
    }
    w.flush().unwrap();
    let json = tmp("a320-alone.json");
    let out = Command::new(env!("CARGO_BIN_EXE_psmodel"))
        .args(["flight", alone.to_str().unwrap(), "--aircraft", "A320"])
        .args(["--initial-mass-fraction", "0.8"])
        .args(["--summary-json", json.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    assert_eq!(s["trip_fuel_kg"].as_f64().unwrap(), fuel);
    // Points: every row of the computed flights, once.
    assert_eq!(
        points.lines().count() - 1,
        2 * 223,
        "{}",
        points.lines().count()
    );
    // The inventory adds up.
    assert_eq!(inventory["flights"], 4);
    assert_eq!(inventory["flights_computed"], 2);
    assert_eq!(inventory["flights_skipped"]["not_modelled"], 1);
    let total = inventory["total"]["trip_fuel_kg"].as_f64().unwrap();
    let neo_fuel: f64 = neo["trip_fuel_kg"].parse().unwrap();
    assert!((total - (fuel + neo_fuel)).abs() < 1e-9 * total);
}

#[test]
fn csv_gzip_and_parquet_give_the_same_bytes_with_any_thread_count() {
    let (f1, p1, _) = fleet(&data("fleet_sample.csv"), &["--threads", "1"], "t1");
    let (f2, p2, _) = fleet(&data("fleet_sample.csv"), &["--threads", "2"], "t2");
    assert_eq!(f1, f2);
    assert_eq!(p1, p2);
    let (fg, pg, _) = fleet(&gzip(&data("fleet_sample.csv")), &["--threads", "2"], "gz");
    assert_eq!(f1, fg);
    assert_eq!(p1, pg);
    let (fp, pp, _) = fleet(&data("fleet_sample.parquet"), &["--threads", "2"], "pq");
    assert_eq!(f1, fp);
    assert_eq!(p1, pp);
    // The estimated masses (the default) are within the types' limits.
    for r in rows(&f1).iter().filter(|r| r["status"] == "computed") {
        let m: f64 = r["initial_mass_kg"].parse().unwrap();
        assert!((50_000.0..80_000.0).contains(&m), "{r:?}");
        assert_eq!(r["mass_source"], "estimate");
    }
}

/// Blocks parsed on the workers and the CSV reader's rows after them come back in the
/// input's order: a file of several blocks (the sample's aircraft six times over, under
/// other addresses) gives the same bytes for 1, 2 and 3 threads, and so does the same
/// file with a quoted cell two thirds in (the CSV reader reads the rest, from the block
/// of that row on).
#[test]
fn blocks_and_rows_of_the_csv_reader_keep_their_order_on_any_thread_count() {
    let text = std::fs::read_to_string(data("fleet_sample.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let mut plain = format!("{header}\n");
    for line in lines {
        for k in 0..6 {
            plain.push_str(&format!("{k}{line}\n"));
        }
    }
    assert!(
        plain.len() > 4 << 17,
        "{} bytes: several blocks",
        plain.len()
    );
    // The same values, one cell quoted about two thirds in.
    let at = plain[2 * plain.len() / 3..].find("\n").unwrap() + 2 * plain.len() / 3 + 1;
    let comma = plain[at..].find(',').unwrap() + at + 1;
    let end = plain[comma..].find(',').unwrap() + comma;
    let quoted = format!(
        "{}\"{}\"{}",
        &plain[..comma],
        &plain[comma..end],
        &plain[end..]
    );
    let (plain_path, quoted_path) = (tmp("blocks-plain.csv"), tmp("blocks-quoted.csv"));
    std::fs::write(&plain_path, &plain).unwrap();
    std::fs::write(&quoted_path, &quoted).unwrap();
    let mass = ["--initial-mass-fraction", "0.8"];
    let run = |path: &Path, threads: &str, tag: &str| {
        let extra = [&mass[..], &["--threads", threads]].concat();
        let (f, p, _) = fleet(path, &extra, tag);
        (f, p)
    };
    let one = run(&plain_path, "1", "b1");
    let flights = rows(&one.0);
    assert_eq!(flights.len(), 4 * 6);
    let points: usize = flights
        .iter()
        .map(|r| r["points"].parse::<usize>().unwrap())
        .sum();
    assert_eq!(points, plain.lines().count() - 1);
    let computed = flights.iter().filter(|r| r["status"] == "computed");
    let computed: usize = computed
        .map(|r| r["points"].parse::<usize>().unwrap())
        .sum();
    assert_eq!(one.1.lines().count(), 1 + computed);
    for threads in ["2", "3"] {
        assert_eq!(run(&plain_path, threads, "bn"), one, "{threads} threads");
    }
    for threads in ["1", "2", "3"] {
        assert_eq!(
            run(&quoted_path, threads, "bq"),
            one,
            "quoted, {threads} threads"
        );
    }
}

/// A failing output ends the run with the error, whatever the thread count: the
/// workers stop, and the reading stops with them (it once waited for them forever).
#[cfg(target_os = "linux")]
#[test]
fn a_failing_output_ends_the_run_with_its_error() {
    let text = std::fs::read_to_string(data("fleet_sample.csv")).unwrap();
    let mut lines = text.lines();
    let mut big = format!("{}\n", lines.next().unwrap());
    for line in lines {
        for k in 0..6 {
            big.push_str(&format!("{k}{line}\n"));
        }
    }
    let path = tmp("full.csv");
    std::fs::write(&path, &big).unwrap();
    for threads in ["1", "2"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_psmodel"))
            .arg("fleet")
            .arg(&path)
            .args(["--initial-mass-fraction", "0.8", "--threads", threads])
            .args(["--points", "/dev/full"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let started = std::time::Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if started.elapsed().as_secs() > 60 {
                let _ = child.kill();
                panic!("{threads} threads: still running after 60 s");
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
        assert!(!status.success(), "{threads} threads");
        assert!(
            err.contains("writing the output"),
            "{threads} threads: {err}"
        );
    }
}

#[test]
fn bad_arguments_are_named() {
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_psmodel"))
            .arg("fleet")
            .args(args)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let sample = data("fleet_sample.csv");
    let s = sample.to_str().unwrap();
    let (code, err) = run(&[s, "--flight-id", "nope"]);
    assert_ne!(code, Some(0));
    assert!(err.contains("--flight-id: no column 'nope'"), "{err}");
    let (_, err) = run(&[s, "--initial-mass-fraction", "7"]);
    assert!(
        err.contains("--initial-mass-fraction = 7 is invalid"),
        "{err}"
    );
    let (_, err) = run(&[s, "--aircraft-column", "type", "--threads", "1"]);
    assert!(err.contains("no type column 'type'"), "{err}");
    let (_, err) = run(&["/nonexistent/file.parquet"]);
    assert!(err.contains("/nonexistent/file.parquet"), "{err}");
}

#[test]
fn parquet_output_holds_the_csv_values() {
    let (f_csv, p_csv, _) = fleet(
        &data("fleet_sample.csv"),
        &["--initial-mass-fraction", "0.8"],
        "out-csv",
    );
    let (flights, points) = (tmp("out-flights.parquet"), tmp("out-points.parquet"));
    let out = Command::new(env!("CARGO_BIN_EXE_psmodel"))
        .arg("fleet")
        .arg(data("fleet_sample.csv"))
        .args(["--initial-mass-fraction", "0.8"])
        .args(["-o", flights.to_str().unwrap()])
        .args(["--points", points.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Read back through `psmodel fleet`'s own Parquet reader: the flights table as
    // input of a fleet run is not meaningful, so compare cell by cell with a small
    // reader of the record API instead.
    for (parquet_path, csv_text) in [(&flights, &f_csv), (&points, &p_csv)] {
        use parquet::file::reader::{FileReader, SerializedFileReader};
        let reader = SerializedFileReader::new(std::fs::File::open(parquet_path).unwrap()).unwrap();
        let mut expected = csv::Reader::from_reader(csv_text.as_bytes());
        let header: Vec<String> = expected
            .headers()
            .unwrap()
            .iter()
            .map(String::from)
            .collect();
        let fields = reader
            .metadata()
            .file_metadata()
            .schema_descr()
            .root_schema()
            .get_fields()
            .to_vec();
        assert_eq!(
            fields
                .iter()
                .map(|f| f.name().to_string())
                .collect::<Vec<_>>(),
            header
        );
        let mut n = 0;
        for (row, want) in reader.get_row_iter(None).unwrap().zip(expected.records()) {
            let (row, want) = (row.unwrap(), want.unwrap());
            for ((_, field), cell) in row.get_column_iter().zip(want.iter()) {
                use parquet::record::Field;
                let got = match field {
                    Field::Null => String::new(),
                    Field::Str(s) => s.clone(),
                    Field::Long(x) => x.to_string(),
                    Field::Double(x) => format!("{x}"),
                    other => panic!("{other:?}"),
                };
                assert_eq!(got, cell);
            }
            n += 1;
        }
        assert_eq!(n, csv_text.lines().count() - 1);
    }
}
