//! The bounded CSV reader (`psmodel::csv_rows`, used by `psmodel batch` and the aircraft
//! file) against the `csv` crate on arbitrary bytes: the same rows and fields whenever no
//! row is over the limits, never a row over them, line numbers that never go back.
#![no_main]

use libfuzzer_sys::fuzz_target;
use psmodel::csv_rows::{CsvRows, MAX_FIELDS, MAX_ROW_BYTES};

fuzz_target!(|data: &[u8]| {
    let mut reader = CsvRows::new(data);
    let mut record = csv::ByteRecord::new();
    let mut rows = Vec::new();
    let mut all_kept = true;
    let mut last_line = 0;
    let total_lines = 1 + data.iter().filter(|&&b| b == b'\n').count() as u64;
    while let Some(row) = reader.next_byte_row(&mut record).expect("a slice reads") {
        let span = match &row {
            Ok(span) => *span,
            Err(e) => e.span(),
        };
        // (A lone '\r' ends a row but not a line: two rows may share one.)
        assert!(
            span.first_line >= last_line,
            "{span:?} after line {last_line}"
        );
        assert!(span.first_line <= span.last_line && span.last_line <= total_lines);
        last_line = span.last_line;
        match row {
            Ok(_) => {
                assert!(record.as_slice().len() <= MAX_ROW_BYTES && record.len() <= MAX_FIELDS);
                rows.push(record.clone());
            }
            Err(e) => {
                assert!(!e.to_string().is_empty());
                all_kept = false;
            }
        }
    }
    if all_kept {
        let want: Vec<csv::ByteRecord> = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(data)
            .byte_records()
            .map(|r| r.expect("a slice reads"))
            .collect();
        assert_eq!(rows, want);
    }
});
