//! Tables of rows from CSV (plain or gzip) and Parquet files, seen the same way: a header
//! of column names, then rows of text cells. The trajectory reader (`ColumnMap`) reads
//! numbers and timestamps from text, so a Parquet value is written as the text a CSV
//! export would hold (numbers in Rust's shortest form, booleans as `true`/`false`,
//! timestamps as Unix seconds).

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

/// A file's kind, from its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    Csv,
    CsvGzip,
    Parquet,
}

impl FileKind {
    /// `.parquet` / `.pq`, `.gz` (gzip-compressed CSV), anything else CSV.
    pub fn of(path: &Path) -> FileKind {
        let name = path.to_string_lossy().to_ascii_lowercase();
        if name.ends_with(".parquet") || name.ends_with(".pq") {
            FileKind::Parquet
        } else if name.ends_with(".gz") {
            FileKind::CsvGzip
        } else {
            FileKind::Csv
        }
    }
}

/// Rows of one file.
pub enum Table {
    Csv {
        reader: csv::Reader<Box<dyn Read + Send>>,
        record: csv::ByteRecord,
    },
    Parquet {
        rows: parquet::record::reader::RowIter<'static>,
        cells: Vec<String>,
        /// Per column: ticks per second of an integer timestamp (nanosecond timestamps
        /// come as plain integers), else `None`.
        timestamp_ticks: Vec<Option<f64>>,
    },
}

impl Table {
    /// Opens `path` and reads its header.
    pub fn open(path: &Path) -> Result<(Table, Vec<String>), String> {
        let name = path.display();
        let file = File::open(path).map_err(|e| format!("{name}: {e}"))?;
        match FileKind::of(path) {
            FileKind::Csv | FileKind::CsvGzip => {
                let input: Box<dyn Read + Send> = if FileKind::of(path) == FileKind::CsvGzip {
                    Box::new(flate2::read::MultiGzDecoder::new(BufReader::new(file)))
                } else {
                    Box::new(file)
                };
                let mut reader = csv::ReaderBuilder::new().flexible(true).from_reader(input);
                let header = reader
                    .byte_headers()
                    .map_err(|e| format!("{name}: reading the header: {e}"))?
                    .iter()
                    .map(|h| String::from_utf8_lossy(h).trim().to_string())
                    .collect();
                let record = csv::ByteRecord::new();
                Ok((Table::Csv { reader, record }, header))
            }
            FileKind::Parquet => {
                use parquet::file::reader::{FileReader, SerializedFileReader};
                let reader = SerializedFileReader::new(file)
                    .map_err(|e| format!("{name}: not a readable Parquet file: {e}"))?;
                use parquet::basic::{LogicalType, TimeUnit};
                let schema = reader.metadata().file_metadata().schema_descr_ptr();
                let fields = schema.root_schema().get_fields();
                let header: Vec<String> = fields.iter().map(|f| f.name().to_string()).collect();
                let timestamp_ticks = fields
                    .iter()
                    .map(|f| match f.get_basic_info().logical_type_ref() {
                        Some(LogicalType::Timestamp { unit, .. }) => Some(match *unit {
                            TimeUnit::MILLIS => 1e3,
                            TimeUnit::MICROS => 1e6,
                            TimeUnit::NANOS => 1e9,
                        }),
                        _ => None,
                    })
                    .collect();
                let rows = parquet::record::reader::RowIter::from_file_into(Box::new(reader));
                let cells = vec![String::new(); header.len()];
                Ok((
                    Table::Parquet {
                        rows,
                        cells,
                        timestamp_ticks,
                    },
                    header,
                ))
            }
        }
    }

    /// Reads the next row and calls `each` with a cell getter; `Ok(false)` at the end.
    /// A cell that is not UTF-8 reads as missing.
    pub fn next_row<F>(&mut self, each: F) -> Result<bool, String>
    where
        F: for<'c> FnOnce(&dyn Fn(usize) -> Option<&'c str>),
    {
        match self {
            Table::Csv { reader, record } => {
                if !reader.read_byte_record(record).map_err(|e| e.to_string())? {
                    return Ok(false);
                }
                let r: &csv::ByteRecord = record;
                each(&|i| r.get(i).and_then(|b| std::str::from_utf8(b).ok()));
                Ok(true)
            }
            Table::Parquet {
                rows,
                cells,
                timestamp_ticks,
            } => {
                let Some(row) = rows.next() else {
                    return Ok(false);
                };
                let row = row.map_err(|e| e.to_string())?;
                let columns = row.get_column_iter().zip(timestamp_ticks.iter());
                for (((_, field), ticks), cell) in columns.zip(cells.iter_mut()) {
                    cell.clear();
                    write_field(cell, field, *ticks);
                }
                let c: &[String] = cells;
                each(&|i| c.get(i).map(String::as_str));
                Ok(true)
            }
        }
    }
}

/// A Parquet value as the text a CSV export would hold (empty for null and for nested
/// values, which no trajectory column is).
fn write_field(cell: &mut String, field: &parquet::record::Field, ticks: Option<f64>) {
    use parquet::record::Field;
    use std::fmt::Write;
    let _ = match field {
        Field::Null => Ok(()),
        Field::Bool(b) => write!(cell, "{b}"),
        Field::Byte(x) => write!(cell, "{x}"),
        Field::Short(x) => write!(cell, "{x}"),
        Field::Int(x) => write!(cell, "{x}"),
        Field::Long(x) => match ticks {
            Some(per_s) => write!(cell, "{}", *x as f64 / per_s),
            None => write!(cell, "{x}"),
        },
        Field::UByte(x) => write!(cell, "{x}"),
        Field::UShort(x) => write!(cell, "{x}"),
        Field::UInt(x) => write!(cell, "{x}"),
        Field::ULong(x) => write!(cell, "{x}"),
        Field::Float(x) => write!(cell, "{x}"),
        Field::Double(x) => write!(cell, "{x}"),
        Field::Str(s) => write!(cell, "{s}"),
        // Timestamps as Unix seconds (a plain number reads as Unix seconds).
        Field::TimestampMillis(ms) => write!(cell, "{}", *ms as f64 / 1e3),
        Field::TimestampMicros(us) => write!(cell, "{}", *us as f64 / 1e6),
        _ => Ok(()),
    };
}
