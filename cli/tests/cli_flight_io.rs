//! `psmodel flight` and `psmodel envelope` at the edges of their input and output:
//! negative numbers as named-field errors, rows carried through byte for byte, and a
//! reader that goes away early.

use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};

fn psmodel() -> Command {
    Command::new(env!("CARGO_BIN_EXE_psmodel"))
}

/// `psmodel flight -` (the trajectory on standard input) for an A320 at 0.8 MTOM.
fn flight_stdin_command() -> Command {
    let mut c = psmodel();
    c.args([
        "flight",
        "-",
        "--aircraft",
        "A320",
        "--initial-mass-fraction",
        "0.8",
    ]);
    c
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("psmodel-cli-io-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr_of(args: &[&str]) -> (Option<i32>, String) {
    let out = psmodel().args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn negative_numbers_are_named_field_errors() {
    let cases: [(&[&str], &str); 6] = [
        (
            &["flight", "--initial-mass-kg", "-5"],
            "--initial-mass-kg = -5 is invalid (allowed: 22065 to 110323 kg",
        ),
        (
            &["flight", "--initial-mass-fraction", "-0.5"],
            "--initial-mass-fraction = -0.5 is invalid (allowed: 0.3 to 1.5",
        ),
        (
            &["flight", "--smoothing-s", "-1"],
            "--smoothing-s = -1 is invalid (allowed: 0 to 3600 s",
        ),
        (
            &["flight", "--deterioration-factor", "-1"],
            "deterioration_factor = -1 is invalid",
        ),
        (
            &["envelope", "--aircraft", "A320", "--mass-kg", "-1"],
            "--mass-kg = -1 is invalid (allowed: 14710 to 110323 kg",
        ),
        (
            &["envelope", "--aircraft", "A320", "--mass-fraction", "-1"],
            "--mass-fraction = -1 is invalid",
        ),
    ];
    for (args, expected) in cases {
        let (code, err) = stderr_of(args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
    }
}

#[test]
fn every_input_cell_is_carried_through_verbatim() {
    let dir = temp_dir("verbatim");
    let input = dir.join("odd.csv");
    let output = dir.join("out.csv");
    let mut text: Vec<u8> = b"time_s, flight_level ,mach,note\n".to_vec();
    for k in 0..40 {
        text.extend(format!("{k}, 350 ,0.78,\"a, b\"\n").as_bytes());
    }
    text.extend(b"40, 350 ,0.78\n"); // one field short
    text.extend(b"41, 350 ,0.78,x,extra1,extra2\n"); // two fields too many
    text.extend(b"42, 350 ,0.78,caf\xe9 latin-1\n"); // not UTF-8
    text.extend(b"43, 350 ,0.7\xff8,y\n"); // not UTF-8 in a number
    for k in 44..80 {
        text.extend(format!("{k}, 350 ,0.78,z\n").as_bytes());
    }
    std::fs::write(&input, &text).unwrap();
    let out = psmodel()
        .args(["flight", input.to_str().unwrap(), "--aircraft", "A320"])
        .args(["--initial-mass-kg", "64000", "-o", output.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("2 rows do not have the header's 4 fields"),
        "{stdout}"
    );
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .from_path(&output)
        .unwrap();
    let header = reader.byte_headers().unwrap().clone();
    assert_eq!(&header[1], b" flight_level ");
    assert_eq!(header.len(), 4 + 15);
    let rows: Vec<csv::ByteRecord> = reader.byte_records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 80);
    let status = |r: &csv::ByteRecord| String::from_utf8_lossy(&r[18]).into_owned();
    // Spaces and a quoted comma survive; the model read " 350 " as FL 350.
    assert_eq!(&rows[0][1], b" 350 ");
    assert_eq!(&rows[0][3], b"a, b");
    assert!(status(&rows[0]).starts_with("ok"), "{}", status(&rows[0]));
    // The short row is padded, and says so.
    assert_eq!(rows[40].len(), 19);
    assert_eq!(&rows[40][3], b"");
    assert_eq!(status(&rows[40]), "ok|field_count=3 (header 4)");
    // The extra fields come after the status column.
    assert_eq!(rows[41].len(), 21);
    assert_eq!(&rows[41][3], b"x");
    assert_eq!(status(&rows[41]), "ok|field_count=6 (header 4)");
    assert_eq!(
        (&rows[41][19], &rows[41][20]),
        (&b"extra1"[..], &b"extra2"[..])
    );
    // Non-UTF-8 bytes are copied as they are; in a number they make it unreadable.
    assert_eq!(&rows[42][3], b"caf\xe9 latin-1");
    assert!(status(&rows[42]).starts_with("ok"));
    assert_eq!(&rows[43][2], b"0.7\xff8");
    assert_eq!(
        status(&rows[43]),
        "bridged|invalid_speed:mach=missing (allowed 0..0.99)"
    );
    std::fs::remove_dir_all(dir).ok();
}

/// Runs `psmodel` with its standard output a pipe that is closed at once; returns
/// whether it ended well and its standard error. Well: exit code 0, or (Unix, where
/// `main` restores the default SIGPIPE disposition like other command-line tools) the
/// quiet end by SIGPIPE.
fn with_closed_stdout(args: &[&str]) -> (bool, String) {
    let mut child = psmodel()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    #[cfg(unix)]
    let by_sigpipe = std::os::unix::process::ExitStatusExt::signal(&status) == Some(13);
    #[cfg(not(unix))]
    let by_sigpipe = false;
    (status.code() == Some(0) || by_sigpipe, err)
}

#[test]
fn a_closed_pipe_is_not_a_crash() {
    // `psmodel flight | head -3`, for the summary table and for `-o -`.
    for args in [&["flight"][..], &["flight", "-o", "-"][..]] {
        let (ok, err) = with_closed_stdout(args);
        assert!(ok, "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // And the whole CSV on standard output when it is read.
    let out = psmodel().args(["flight", "-o", "-"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 6662, "header and 6,661 rows");
    assert!(text.starts_with("timestamp,latitude_deg,"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("trip fuel"));
}

/// Issue 11 item 1: one huge cell in the first row used to make every buffered row as
/// large as it (626 MB for an 8 MB cell); a cell over 1 MiB aborted the run.
#[test]
fn a_huge_cell_is_a_row_of_its_own_and_memory_follows_the_data() {
    let dir = temp_dir("huge-cell");
    let input = dir.join("huge.csv");
    let mut text = String::from("time_s,flight_level,mach,note\n");
    text.push_str(&format!("0,350,0.78,{}\n", "x".repeat(3 << 20)));
    for t in 1..2000 {
        text.push_str(&format!("{t},350,0.78,\n"));
    }
    std::fs::write(&input, text).unwrap();
    let (output, json) = (dir.join("out.csv"), dir.join("summary.json"));
    let out = psmodel()
        .args(["flight", input.to_str().unwrap(), "--aircraft", "A320"])
        .args(["--initial-mass-fraction", "0.8"])
        .args(["-o", output.to_str().unwrap()])
        .args(["--summary-json", json.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let written = std::fs::read_to_string(&output).unwrap();
    let mut rows = csv::Reader::from_reader(written.as_bytes());
    let statuses: Vec<String> = rows
        .records()
        .map(|r| r.unwrap().iter().next_back().unwrap().to_string())
        .collect();
    // One output row per input row; the huge one bridged with its reason.
    assert_eq!(statuses.len(), 2000);
    assert!(statuses[0].contains("invalid_time"), "{}", statuses[0]);
    assert!(
        statuses[1..].iter().all(|s| s.starts_with("ok")),
        "{:?}",
        &statuses[1..4]
    );
    let summary = std::fs::read_to_string(&json).unwrap();
    assert!(
        summary.contains("at most 1048576 bytes = 1 MiB are read"),
        "{summary}"
    );
    // The output holds no copy of the cell.
    assert!(written.len() < 1 << 20, "{} bytes", written.len());
}

/// `psmodel flight` with its input on standard input (read on three threads with
/// `--threads 2`, whatever its size) and `args`: exit code, output file, summary
/// JSON, standard error.
fn flight_from_stdin(input: &[u8], args: &[&str], dir: &std::path::Path, tag: &str) -> Output {
    let (output, json) = (
        dir.join(format!("{tag}.csv")),
        dir.join(format!("{tag}.json")),
    );
    let mut child = flight_stdin_command()
        .args(args)
        .args(["-o", output.to_str().unwrap()])
        .args(["--summary-json", json.to_str().unwrap()])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let feeding = std::thread::spawn(move || std::io::Write::write_all(&mut stdin, &input));
    let out = child.wait_with_output().unwrap();
    feeding.join().unwrap().unwrap();
    Output {
        code: out.status.code(),
        csv: std::fs::read(output).unwrap_or_default(),
        json: std::fs::read_to_string(json).unwrap_or_default(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[derive(Debug, PartialEq)]
struct Output {
    code: Option<i32>,
    csv: Vec<u8>,
    json: String,
    stderr: String,
}

/// Issue 14 item 3: the reader, processor and writer threads of a large input give the
/// bytes of one thread, over many blocks of rows and with every kind of odd row.
#[test]
fn three_threads_write_the_bytes_of_one() {
    let dir = temp_dir("threads");
    let sample = include_str!("../../data/sample_flight.csv");
    let (header, rows) = sample.split_once('\n').unwrap();
    // The sample twice (the second copy 3 h later: two flights), with odd rows in it:
    // quoted cells, short and long rows, bytes that are not UTF-8, a row over 1 MiB.
    let mut text: Vec<u8> = format!("{header},note\n").into_bytes();
    for copy in 0..2 {
        for (k, row) in rows.lines().enumerate() {
            let row = match copy {
                0 => row.to_string(),
                _ => row.replacen("T06:", "T09:", 1).replacen("T07:", "T10:", 1),
            };
            match k % 997 {
                10 => text.extend(format!("{row},\"a, \"\"b\"\"\"\n").as_bytes()),
                20 => text.extend(format!("{row}\n").as_bytes()),
                30 => text.extend(format!("{row},x,extra\n").as_bytes()),
                40 => text.extend(format!("{row},caf\u{e9}\n").as_bytes()),
                50 => {
                    text.extend(row.as_bytes());
                    text.extend(b",\xff\n");
                }
                _ => text.extend(format!("{row},\n").as_bytes()),
            }
            if copy == 1 && k == 3000 {
                text.extend(format!("{row},{}\n", "y".repeat(1100 << 10)).as_bytes());
            }
        }
    }
    for args in [&[][..], &["--lto", "--smoothing-s", "0"][..]] {
        let one = flight_from_stdin(&text, &[args, &["--threads", "1"]].concat(), &dir, "one");
        let three = flight_from_stdin(&text, &[args, &["--threads", "2"]].concat(), &dir, "two");
        assert_eq!(one.code, Some(0), "{}", one.stderr);
        assert!(one.json.contains("\"points\": 13323,"), "{}", one.json);
        assert_eq!(
            one.csv.iter().filter(|&&b| b == b'\n').count(),
            2 * 6661 + 2
        );
        // The whole output, the summary and the messages.
        assert!(
            one == three,
            "{args:?}: outputs differ ({} and {} bytes)",
            one.csv.len(),
            three.csv.len()
        );
    }
    std::fs::remove_dir_all(dir).ok();
}

/// A write error on the writer thread ends the run with the error (the reader and
/// processor threads stop, nothing hangs).
#[cfg(target_os = "linux")]
#[test]
fn three_threads_end_on_a_write_error() {
    let sample = include_bytes!("../../data/sample_flight.csv");
    for threads in ["1", "2"] {
        let mut child = flight_stdin_command()
            .args(["--threads", threads, "-o", "/dev/full"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        // Far more than the queues hold: a reader that went on would block here.
        let feeding = std::thread::spawn(move || {
            for _ in 0..20 {
                if std::io::Write::write_all(&mut stdin, sample).is_err() {
                    return;
                }
            }
        });
        let out = child.wait_with_output().unwrap();
        feeding.join().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{threads}: {err}");
        assert!(
            err.contains("writing the output: No space left on device"),
            "{threads}: {err}"
        );
    }
}
