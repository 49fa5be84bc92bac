//! Output tables as CSV or Parquet (by the file's name), from the same text cells: a CSV
//! gets them as they are; a Parquet file gets typed columns (text, 64-bit integers,
//! doubles), an empty cell as null. The numbers are written by `csv_number` in their
//! shortest round-trip form, so the Parquet doubles are exactly the CSV's numbers.

use super::common::write_csv_field;
use super::table_input::FileKind;
use parquet::basic::{LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Text,
    Integer,
    Number,
}

/// Rows per Parquet row group (bounds the memory of a large points table).
const ROWS_PER_GROUP: usize = 65_536;

/// A table being written.
pub enum TableSink {
    Csv(Box<CsvTable>),
    Parquet(Box<ParquetTable>),
}

/// A CSV file written a line at a time, in the `csv` crate's default dialect (a field is
/// quoted when it holds a comma, a quote or a line break; `\n` ends a line) for rows of
/// more than one column, without its per-byte state machine.
pub struct CsvTable {
    out: Box<dyn Write + Send>,
    line: Vec<u8>,
}

impl CsvTable {
    fn write_cells<'c>(
        &mut self,
        cells: impl IntoIterator<Item = &'c [u8]>,
    ) -> std::io::Result<()> {
        self.line.clear();
        for (k, cell) in cells.into_iter().enumerate() {
            if k > 0 {
                self.line.push(b',');
            }
            write_csv_field(&mut self.line, cell);
        }
        self.line.push(b'\n');
        self.out.write_all(&self.line)
    }
}

impl TableSink {
    /// Creates `path` ('-': CSV on standard output) with these columns and kinds.
    pub fn create(path: &Path, columns: &[(&str, Kind)]) -> Result<TableSink, String> {
        let name = path.display();
        if path.as_os_str() != "-" && FileKind::of(path) == FileKind::Parquet {
            let file = std::fs::File::create(path).map_err(|e| format!("{name}: {e}"))?;
            return ParquetTable::new(file, columns)
                .map(|t| TableSink::Parquet(Box::new(t)))
                .map_err(|e| format!("{name}: {e}"));
        }
        let out: Box<dyn Write + Send> = if path.as_os_str() == "-" {
            Box::new(std::io::BufWriter::with_capacity(
                1 << 16,
                std::io::stdout(),
            ))
        } else {
            let f = std::fs::File::create(path).map_err(|e| format!("{name}: {e}"))?;
            Box::new(std::io::BufWriter::with_capacity(1 << 16, f))
        };
        let mut w = CsvTable {
            out,
            line: Vec::new(),
        };
        w.write_cells(columns.iter().map(|c| c.0.as_bytes()))
            .map_err(|e| format!("{name}: {e}"))?;
        Ok(TableSink::Csv(Box::new(w)))
    }

    /// Writes one row (as many cells as columns).
    pub fn write_row(&mut self, cells: &[String]) -> Result<(), String> {
        match self {
            TableSink::Csv(w) => w
                .write_cells(cells.iter().map(String::as_bytes))
                .map_err(|e| e.to_string()),
            TableSink::Parquet(t) => t.write_row(cells).map_err(|e| e.to_string()),
        }
    }

    /// Whether the table is a CSV file.
    pub fn is_csv(&self) -> bool {
        matches!(self, TableSink::Csv(_))
    }

    /// Writes one CSV line as given (its cells already written as `write_row` writes
    /// them, with the commas and the final line feed) if the table is a CSV file;
    /// `Ok(false)` for a Parquet table.
    pub fn write_csv_line(&mut self, line: &[u8]) -> Result<bool, String> {
        match self {
            TableSink::Csv(w) => w
                .out
                .write_all(line)
                .map(|_| true)
                .map_err(|e| e.to_string()),
            TableSink::Parquet(_) => Ok(false),
        }
    }

    /// Flushes and closes the file.
    pub fn finish(self) -> Result<(), String> {
        match self {
            TableSink::Csv(mut w) => w.out.flush().map_err(|e| e.to_string()),
            TableSink::Parquet(t) => t.finish().map_err(|e| e.to_string()),
        }
    }
}

/// One column's values of the current row group.
enum Buffer {
    Text(Vec<ByteArray>),
    Integer(Vec<i64>),
    Number(Vec<f64>),
}

/// A Parquet file written a row group at a time.
pub struct ParquetTable {
    writer: SerializedFileWriter<std::fs::File>,
    columns: Vec<(Buffer, Vec<i16>)>,
    rows: usize,
}

impl ParquetTable {
    fn new(file: std::fs::File, columns: &[(&str, Kind)]) -> parquet::errors::Result<Self> {
        let fields = columns
            .iter()
            .map(|(name, kind)| {
                let (physical, logical) = match kind {
                    Kind::Text => (PhysicalType::BYTE_ARRAY, Some(LogicalType::String)),
                    Kind::Integer => (PhysicalType::INT64, None),
                    Kind::Number => (PhysicalType::DOUBLE, None),
                };
                Type::primitive_type_builder(name, physical)
                    .with_repetition(Repetition::OPTIONAL)
                    .with_logical_type(logical)
                    .build()
                    .map(Arc::new)
            })
            .collect::<parquet::errors::Result<Vec<_>>>()?;
        let schema = Type::group_type_builder("schema")
            .with_fields(fields)
            .build()?;
        let props = WriterProperties::builder()
            .set_compression(parquet::basic::Compression::SNAPPY)
            .build();
        let writer = SerializedFileWriter::new(file, Arc::new(schema), Arc::new(props))?;
        let columns = columns
            .iter()
            .map(|(_, kind)| {
                let b = match kind {
                    Kind::Text => Buffer::Text(Vec::new()),
                    Kind::Integer => Buffer::Integer(Vec::new()),
                    Kind::Number => Buffer::Number(Vec::new()),
                };
                (b, Vec::new())
            })
            .collect();
        Ok(ParquetTable {
            writer,
            columns,
            rows: 0,
        })
    }

    fn write_row(&mut self, cells: &[String]) -> parquet::errors::Result<()> {
        for ((buffer, defined), cell) in self.columns.iter_mut().zip(cells) {
            let present = match buffer {
                Buffer::Text(v) => {
                    let ok = !cell.is_empty();
                    if ok {
                        v.push(ByteArray::from(cell.as_str()));
                    }
                    ok
                }
                Buffer::Integer(v) => match cell.parse::<i64>() {
                    Ok(x) => {
                        v.push(x);
                        true
                    }
                    Err(_) => false,
                },
                Buffer::Number(v) => match cell.parse::<f64>() {
                    Ok(x) => {
                        v.push(x);
                        true
                    }
                    Err(_) => false,
                },
            };
            defined.push(i16::from(present));
        }
        self.rows += 1;
        if self.rows == ROWS_PER_GROUP {
            self.flush_group()?;
        }
        Ok(())
    }

    fn flush_group(&mut self) -> parquet::errors::Result<()> {
        if self.rows == 0 {
            return Ok(());
        }
        let mut group = self.writer.next_row_group()?;
        for (buffer, defined) in &mut self.columns {
            let Some(mut column) = group.next_column()? else {
                break;
            };
            match buffer {
                Buffer::Text(v) => {
                    column
                        .typed::<ByteArrayType>()
                        .write_batch(v, Some(defined), None)?;
                    v.clear();
                }
                Buffer::Integer(v) => {
                    column
                        .typed::<Int64Type>()
                        .write_batch(v, Some(defined), None)?;
                    v.clear();
                }
                Buffer::Number(v) => {
                    column
                        .typed::<DoubleType>()
                        .write_batch(v, Some(defined), None)?;
                    v.clear();
                }
            }
            defined.clear();
            column.close()?;
        }
        group.close()?;
        self.rows = 0;
        Ok(())
    }

    fn finish(mut self) -> parquet::errors::Result<()> {
        self.flush_group()?;
        self.writer.close()?;
        Ok(())
    }
}
