//! `psmodel batch` (the CLI's `batch::process`, compiled in from cli/src) on arbitrary
//! bytes: either a whole-file error (no usable header) or one output row per input row,
//! each with its status.
#![no_main]

use libfuzzer_sys::fuzz_target;
use psmodel::csv_rows::CsvRows;
use psmodel::{AircraftDatabase, ModelOptions};

// The CLI's modules, compiled in from cli/src (the CLI is a binary, not a library).
#[allow(dead_code)]
#[path = "../../cli/src/batch.rs"]
mod batch;
#[allow(dead_code)]
#[path = "../../cli/src/common.rs"]
mod common;
#[allow(dead_code)]
#[path = "../../cli/src/number.rs"]
mod number;

fuzz_target!(|data: &[u8]| {
    let db = AircraftDatabase::embedded();
    let mut out = Vec::new();
    // One or two threads (the same bytes either way, tested in cli/).
    let threads = 1 + usize::from(data.first().is_some_and(|b| b & 1 == 1));
    let Ok((rows, ok)) = batch::process(db, &ModelOptions::default(), threads, data, &mut out)
    else {
        return;
    };
    assert!(ok <= rows);
    // The input's rows as the reader counts them: the header and `rows` data rows.
    let mut reader = CsvRows::new(data);
    let mut record = csv::ByteRecord::new();
    let mut input_rows = 0;
    while reader.next_byte_row(&mut record).unwrap().is_some() {
        input_rows += 1;
    }
    assert_eq!(input_rows, rows + 1);
    let written: Vec<csv::StringRecord> = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(&out[..])
        .records()
        .map(|r| r.expect("the output is UTF-8 CSV"))
        .collect();
    assert_eq!(written.len(), rows + 1);
    let width = written[0].len();
    let mut statuses_ok = 0;
    for row in &written[1..] {
        assert_eq!(row.len(), width, "{row:?}");
        let status = &row[width - 1];
        assert!(!status.is_empty());
        statuses_ok += usize::from(status == "ok");
    }
    assert_eq!(statuses_ok, ok);
});
