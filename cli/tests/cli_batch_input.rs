//! `psmodel batch` on hostile input: empty files, huge cells, stray quotes, numbers too
//! long for a double. Every row still gets an output row with its status.

use std::path::PathBuf;
use std::process::Command;

fn temp_file(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("psm_batch_input_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Runs `psmodel batch <input>`; (exit code, output rows, standard error).
fn batch(input: &PathBuf) -> (i32, Vec<csv::StringRecord>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_psmodel"))
        .arg("batch")
        .arg(input)
        .output()
        .expect("psmodel runs");
    let rows = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(&out.stdout[..])
        .records()
        .map(|r| r.unwrap())
        .collect();
    (
        out.status.code().unwrap_or(-1),
        rows,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const HEADER: &str = "aircraft,mass_kg,mach,flight_level,note\n";
const GOOD: &str = "A320,65000,0.78,350,x\n";

#[test]
fn an_empty_file_is_said_to_be_empty() {
    for (name, text) in [("empty.csv", ""), ("blank.csv", "\n\n")] {
        let (code, rows, err) = batch(&temp_file(name, text.as_bytes()));
        assert_eq!((code, rows.len()), (2, 0), "{err}");
        assert_eq!(
            err.trim_end(),
            "psmodel: error: the input is empty: it has no header row (the first row names \
             the columns; required: aircraft, mass_kg, mach, flight_level)"
        );
    }
}

#[test]
fn a_cell_over_1_mib_is_a_row_error_and_later_rows_are_evaluated() {
    let mut text = HEADER.as_bytes().to_vec();
    text.extend(b"A320,65000,0.78,350,");
    text.extend(std::iter::repeat_n(b'n', 3 << 20));
    text.push(b'\n');
    text.extend(GOOD.repeat(3).as_bytes());
    let (code, rows, err) = batch(&temp_file("huge.csv", &text));
    assert_eq!(code, 0, "{err}");
    assert_eq!(rows.len(), 4);
    let status = rows[0].get(rows[0].len() - 1).unwrap();
    assert_eq!(
        status,
        "the row on line 2 is 3145749 bytes long (at most 1048576 bytes = 1 MiB are read): \
         not read (the row on line 2 is 3145749 bytes long: check it for a stray '\"' (a \
         quoted field runs to the next '\"'))"
    );
    assert_eq!(rows[0].get(0), Some(""));
    for row in &rows[1..] {
        assert_eq!(row.get(row.len() - 1), Some("ok"));
        assert_eq!(row.get(4), Some("x"));
    }
    assert!(err.contains("4 rows, 3 ok, 1 with errors"), "{err}");
}

#[test]
fn a_stray_quote_warns_with_the_line_it_opened_on() {
    let mut text = format!("{HEADER}{GOOD}A320,65000,0.78,350,\"oops\n");
    text.push_str(&GOOD.repeat(19));
    let (code, rows, err) = batch(&temp_file("quote.csv", text.as_bytes()));
    assert_eq!(code, 0, "{err}");
    // Standard CSV: the quote swallows the rest of the file into row 2.
    assert_eq!(rows.len(), 2);
    assert!(
        err.contains(
            "psmodel batch: warning: row 2: the row starting on line 3 runs to line 22 (20 \
             lines): a quoted field opened on line 3"
        ),
        "{err}"
    );
}

#[test]
fn a_number_too_long_for_a_double_is_named_not_infinite() {
    let text = format!("{HEADER}A320,65000,0.78,{},x\n{GOOD}", "3".repeat(400));
    let (code, rows, err) = batch(&temp_file("digits.csv", text.as_bytes()));
    assert_eq!((code, rows.len()), (0, 2), "{err}");
    assert_eq!(
        rows[0].get(rows[0].len() - 1),
        Some(
            format!(
                "flight_level = '{}…' (400 characters) is too large to be represented \
                 (beyond ±1.8e308)",
                "3".repeat(24)
            )
            .as_str()
        )
    );
    assert_eq!(rows[1].get(rows[1].len() - 1), Some("ok"));
}
