//! Tables of rows from CSV (plain or gzip) and Parquet files, seen the same way: a header
//! of column names, then rows of text cells. The trajectory reader (`ColumnMap`) reads
//! numbers and timestamps from text, so a Parquet value is written as the text a CSV
//! export would hold (numbers in Rust's shortest form, booleans as `true`/`false`,
//! timestamps as Unix seconds).

use crate::batch::fast::{plain_line_feeds, read_block, separators};
use std::fs::File;
use std::io::{BufRead, BufReader, Read};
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

/// One row's cells: the text they are in and where each one is (a cell that is not
/// UTF-8 has an inverted range and reads as missing). A plain type rather than a
/// `dyn Fn`, so that reading a cell is inlined where the row is read.
#[derive(Clone, Copy)]
pub struct Cells<'c> {
    text: &'c str,
    ranges: &'c [(usize, usize)],
}

impl<'c> Cells<'c> {
    /// The cells of `text` at `ranges`.
    #[inline]
    pub fn new(text: &'c str, ranges: &'c [(usize, usize)]) -> Self {
        Cells { text, ranges }
    }

    /// Cell `i`; `None` past the row's end or for a cell that is not UTF-8.
    #[inline]
    pub fn get(&self, i: usize) -> Option<&'c str> {
        let &(a, b) = self.ranges.get(i)?;
        self.text.get(a..b)
    }
}

/// A row gathered cell by cell into one text (the CSV reader's and Parquet's rows).
#[derive(Default)]
pub struct RowText {
    text: String,
    ranges: Vec<(usize, usize)>,
    /// Where the next cell starts in `text`.
    cell_start: usize,
}

impl RowText {
    fn clear(&mut self) {
        self.text.clear();
        self.ranges.clear();
        self.cell_start = 0;
    }

    /// Ends the cell written since the last one ended.
    fn end_cell(&mut self) {
        let start = self.cell_start;
        self.cell_start = self.text.len();
        self.ranges.push((start, self.cell_start));
    }

    /// A cell that reads as missing.
    fn missing_cell(&mut self) {
        let at = self.text.len();
        self.ranges.push((at + 1, at));
    }

    fn cells(&self) -> Cells<'_> {
        Cells {
            text: &self.text,
            ranges: &self.ranges,
        }
    }
}

/// What `Table::next_block` read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Next {
    /// A block of plain lines.
    Plain,
    /// The rest is read row by row (`Table::next_row`).
    Rows,
    /// The end of the file.
    End,
}

/// Rows of one file.
pub enum Table {
    Csv(Box<PlainCsv>),
    Parquet {
        rows: parquet::record::reader::RowIter<'static>,
        cells: RowText,
        /// Per column: ticks per second of an integer timestamp (nanosecond timestamps
        /// come as plain integers), else `None`.
        timestamp_ticks: Vec<Option<f64>>,
    },
}

/// A CSV file (plain or gzip) read in blocks of plain lines (UTF-8, no quote, a carriage
/// return only before a line feed, short lines: `batch::fast::plain_lines`) split at
/// the commas in one pass, without the CSV reader and without a copy per row. From the
/// first block that is not plain (or a header that is not) the `csv` crate's reader
/// reads the rest of the file. Both give the same rows: the reader's dialect reads a
/// plain line as its text split at the commas, skips blank lines and takes `\r\n` as
/// a line end.
pub struct PlainCsv {
    input: Box<dyn BufRead + Send>,
    /// The block being read, the byte ranges of its fields (row after row) and each
    /// row's range of `fields`.
    block: String,
    fields: Vec<(usize, usize)>,
    rows: Vec<(usize, usize)>,
    /// The next row of `rows`.
    next: usize,
    /// The CSV reader, once it has taken over, its record and the record's cells.
    reader: Option<(csv::Reader<Box<dyn Read + Send>>, csv::ByteRecord)>,
    cells: RowText,
}

/// The names of a plain header line (UTF-8, no quote, no byte-order mark, no carriage
/// return but before the line feed, not blank), trimmed; `None` if it is not plain.
fn plain_header(line: &[u8]) -> Option<Vec<String>> {
    let line = line.strip_suffix(b"\n").unwrap_or(line);
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    if line.is_empty() || line.starts_with(b"\xEF\xBB\xBF") || line.contains(&b'"') {
        return None;
    }
    if line.contains(&b'\r') {
        return None;
    }
    let text = std::str::from_utf8(line).ok()?;
    Some(text.split(',').map(|h| h.trim().to_string()).collect())
}

impl PlainCsv {
    /// Reads the header of `input` (the file's start).
    fn open(mut input: Box<dyn BufRead + Send>) -> std::io::Result<(PlainCsv, Vec<String>)> {
        let mut first = Vec::new();
        input.read_until(b'\n', &mut first)?;
        let mut table = PlainCsv {
            input,
            block: String::new(),
            fields: Vec::new(),
            rows: Vec::new(),
            next: 0,
            reader: None,
            cells: RowText::default(),
        };
        if let Some(header) = plain_header(&first) {
            return Ok((table, header));
        }
        // The CSV reader from the file's start (it drops a byte-order mark there).
        let input = std::mem::replace(&mut table.input, Box::new(std::io::empty()));
        let source: Box<dyn Read + Send> = Box::new(std::io::Cursor::new(first).chain(input));
        let mut reader = csv::ReaderBuilder::new().flexible(true).from_reader(source);
        let header = reader
            .byte_headers()
            .map_err(std::io::Error::other)?
            .iter()
            .map(|h| String::from_utf8_lossy(h).trim().to_string())
            .collect();
        table.reader = Some((reader, csv::ByteRecord::new()));
        Ok((table, header))
    }

    /// Reads the next row and calls `each` with its cells; `Ok(false)` at the end.
    fn next_row<F: FnOnce(Cells<'_>)>(&mut self, each: F) -> Result<bool, String> {
        loop {
            if let Some((reader, record)) = &mut self.reader {
                if !reader.read_byte_record(record).map_err(|e| e.to_string())? {
                    return Ok(false);
                }
                let cells = &mut self.cells;
                cells.clear();
                for field in record.iter() {
                    match std::str::from_utf8(field) {
                        Ok(text) => {
                            cells.text.push_str(text);
                            cells.end_cell();
                        }
                        Err(_) => cells.missing_cell(),
                    }
                }
                each(cells.cells());
                return Ok(true);
            }
            if let Some(&(a, b)) = self.rows.get(self.next) {
                self.next += 1;
                each(Cells {
                    text: &self.block,
                    ranges: &self.fields[a..b],
                });
                return Ok(true);
            }
            let mut bytes = std::mem::take(&mut self.block).into_bytes();
            read_block(&mut self.input, &mut bytes).map_err(|e| e.to_string())?;
            if bytes.is_empty() {
                return Ok(false);
            }
            match plain_block(bytes) {
                Ok(text) => {
                    self.block = text;
                    self.split_block();
                }
                Err(bytes) => self.switch_to_reader(bytes),
            }
        }
    }

    /// Reads the next block of plain lines into `block` (`Next::Plain`); from the first
    /// block that is not plain, `Next::Rows`: the rest of the file is read by
    /// `next_row`, through the CSV reader. Only before any `next_row`.
    fn next_block(&mut self, block: &mut String) -> Result<Next, String> {
        if self.reader.is_some() || self.next < self.rows.len() {
            return Ok(Next::Rows);
        }
        let mut bytes = std::mem::take(block).into_bytes();
        read_block(&mut self.input, &mut bytes).map_err(|e| e.to_string())?;
        if bytes.is_empty() {
            *block = String::from_utf8(bytes).unwrap_or_default();
            return Ok(Next::End);
        }
        match plain_block(bytes) {
            Ok(text) => {
                *block = text;
                Ok(Next::Plain)
            }
            Err(bytes) => {
                self.switch_to_reader(bytes);
                Ok(Next::Rows)
            }
        }
    }

    /// The CSV reader from `bytes` (a block read, not plain) on, after a line feed so
    /// that the block is not at the reader's start (where a byte-order mark would be
    /// dropped).
    fn switch_to_reader(&mut self, bytes: Vec<u8>) {
        let mut rest = Vec::with_capacity(bytes.len() + 1);
        rest.push(b'\n');
        rest.extend_from_slice(&bytes);
        let input = std::mem::replace(&mut self.input, Box::new(std::io::empty()));
        let source: Box<dyn Read + Send> = Box::new(std::io::Cursor::new(rest).chain(input));
        let reader = csv::ReaderBuilder::new()
            .flexible(true)
            .has_headers(false)
            .from_reader(source);
        self.reader = Some((reader, csv::ByteRecord::new()));
    }

    /// Splits the plain block into rows of fields.
    fn split_block(&mut self) {
        split_plain_lines(self.block.as_bytes(), &mut self.fields, &mut self.rows);
        self.next = 0;
    }
}

/// A block read as plain lines (`plain_line_feeds`), or its bytes if it is not plain.
fn plain_block(bytes: Vec<u8>) -> Result<String, Vec<u8>> {
    match String::from_utf8(bytes) {
        Ok(text) if plain_line_feeds(text.as_bytes()).is_some() => Ok(text),
        Ok(text) => Err(text.into_bytes()),
        Err(e) => Err(e.into_bytes()),
    }
}

/// Splits a block of plain lines into rows of fields, as the CSV reader reads them
/// (blank lines skipped, a `\r` before the line feed dropped): the byte ranges of the
/// fields, row after row, and each row's range of `fields`.
pub fn split_plain_lines(
    bytes: &[u8],
    fields: &mut Vec<(usize, usize)>,
    rows: &mut Vec<(usize, usize)>,
) {
    fields.clear();
    rows.clear();
    let (mut line_start, mut field_start) = (0, 0);
    for at in separators(bytes) {
        if bytes.get(at) == Some(&b',') {
            fields.push((field_start, at));
            field_start = at + 1;
            continue;
        }
        let end = if at > line_start && bytes[at - 1] == b'\r' {
            at - 1
        } else {
            at
        };
        if end > line_start {
            let first = rows.last().map_or(0, |r| r.1);
            fields.push((field_start, end));
            rows.push((first, fields.len()));
        }
        (line_start, field_start) = (at + 1, at + 1);
    }
}

/// Bytes inflated by a thread of their own, a few blocks ahead of the reader (the
/// inflation and the reading of the rows run at the same time).
struct Inflated {
    blocks: std::sync::mpsc::Receiver<std::io::Result<Vec<u8>>>,
    block: Vec<u8>,
    /// Bytes of `block` already read.
    at: usize,
}

/// Bytes per inflated block, and blocks inflated ahead.
const INFLATED_BLOCK_BYTES: usize = 1 << 17;
const INFLATED_BLOCKS_AHEAD: usize = 4;

impl Inflated {
    fn spawn(mut source: impl Read + Send + 'static) -> Inflated {
        let (tx, blocks) = std::sync::mpsc::sync_channel(INFLATED_BLOCKS_AHEAD);
        // Ends at the input's end, at an error, or when the reader is dropped.
        std::thread::spawn(move || loop {
            let mut block = vec![0u8; INFLATED_BLOCK_BYTES];
            let read = loop {
                match source.read(&mut block) {
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                    other => break other,
                }
            };
            let last = !matches!(read, Ok(n) if n > 0);
            let sent = tx.send(read.map(|n| {
                block.truncate(n);
                block
            }));
            if last || sent.is_err() {
                return;
            }
        });
        Inflated {
            blocks,
            block: Vec::new(),
            at: 0,
        }
    }
}

impl Read for Inflated {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.at == self.block.len() {
            match self.blocks.recv() {
                Ok(block) => (self.block, self.at) = (block?, 0),
                // The thread has ended after the last block: the end of the input.
                Err(_) => return Ok(0),
            }
        }
        let n = buf.len().min(self.block.len() - self.at);
        buf[..n].copy_from_slice(&self.block[self.at..self.at + n]);
        self.at += n;
        Ok(n)
    }
}

impl Table {
    /// Opens `path` and reads its header.
    pub fn open(path: &Path) -> Result<(Table, Vec<String>), String> {
        let name = path.display();
        let file = File::open(path).map_err(|e| format!("{name}: {e}"))?;
        match FileKind::of(path) {
            FileKind::Csv | FileKind::CsvGzip => {
                let input: Box<dyn BufRead + Send> = if FileKind::of(path) == FileKind::CsvGzip {
                    let gz = flate2::read::MultiGzDecoder::new(BufReader::new(file));
                    Box::new(BufReader::with_capacity(1 << 16, Inflated::spawn(gz)))
                } else {
                    Box::new(BufReader::with_capacity(1 << 16, file))
                };
                let (table, header) = PlainCsv::open(input)
                    .map_err(|e| format!("{name}: reading the header: {e}"))?;
                Ok((Table::Csv(Box::new(table)), header))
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
                let cells = RowText::default();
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

    /// Reads the next block of plain lines of a CSV file into `block` (to be split by
    /// `split_plain_lines`): `Next::Plain`; `Next::Rows` from the first block that is
    /// not plain, and for Parquet: read the rest by `next_row`. Call it until it says
    /// `Rows` or `End`, then only `next_row`.
    pub fn next_block(&mut self, block: &mut String) -> Result<Next, String> {
        match self {
            Table::Csv(table) => table.next_block(block),
            Table::Parquet { .. } => Ok(Next::Rows),
        }
    }

    /// Reads the next row and calls `each` with its cells; `Ok(false)` at the end.
    /// A cell that is not UTF-8 reads as missing.
    pub fn next_row<F: FnOnce(Cells<'_>)>(&mut self, each: F) -> Result<bool, String> {
        match self {
            Table::Csv(table) => table.next_row(each),
            Table::Parquet {
                rows,
                cells,
                timestamp_ticks,
            } => {
                let Some(row) = rows.next() else {
                    return Ok(false);
                };
                let row = row.map_err(|e| e.to_string())?;
                cells.clear();
                for ((_, field), ticks) in row.get_column_iter().zip(timestamp_ticks.iter()) {
                    write_field(&mut cells.text, field, *ticks);
                    cells.end_cell();
                }
                each(cells.cells());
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The header and rows of `text` as `Table` reads a CSV file.
    fn through_table(text: &[u8]) -> (Vec<String>, Vec<Vec<Option<String>>>) {
        let input: Box<dyn BufRead + Send> = Box::new(std::io::Cursor::new(text.to_vec()));
        let (table, header) = PlainCsv::open(input).unwrap();
        let mut table = Table::Csv(Box::new(table));
        let mut rows = Vec::new();
        rest_row_by_row(&mut table, &mut rows);
        (header, rows)
    }

    /// The table's remaining rows, read one by one, as the first six cells of each (one
    /// past the widest row, to see that missing cells read as None).
    fn rest_row_by_row(table: &mut Table, rows: &mut Vec<Vec<Option<String>>>) {
        loop {
            let mut row = Vec::new();
            let more = table
                .next_row(|cells| {
                    row = (0..6).map(|i| cells.get(i).map(String::from)).collect();
                })
                .unwrap();
            if !more {
                return;
            }
            rows.push(row);
        }
    }

    /// The same read as the fleet's workers read it: blocks of plain lines split by
    /// `split_plain_lines`, then the rest row by row.
    fn through_blocks(text: &[u8]) -> (Vec<String>, Vec<Vec<Option<String>>>) {
        let input: Box<dyn BufRead + Send> = Box::new(std::io::Cursor::new(text.to_vec()));
        let (table, header) = PlainCsv::open(input).unwrap();
        let mut table = Table::Csv(Box::new(table));
        let (mut rows, mut block) = (Vec::new(), String::new());
        let (mut fields, mut lines) = (Vec::new(), Vec::new());
        loop {
            match table.next_block(&mut block).unwrap() {
                Next::End => return (header, rows),
                Next::Plain => {
                    split_plain_lines(block.as_bytes(), &mut fields, &mut lines);
                    for &(a, b) in &lines {
                        let cells = Cells::new(&block, &fields[a..b]);
                        rows.push((0..6).map(|i| cells.get(i).map(String::from)).collect());
                    }
                }
                Next::Rows => break,
            }
        }
        rest_row_by_row(&mut table, &mut rows);
        (header, rows)
    }

    /// The same through the `csv` crate's reader alone (as `Table` read every file
    /// before the plain blocks).
    fn through_csv_reader(text: &[u8]) -> (Vec<String>, Vec<Vec<Option<String>>>) {
        let mut reader = csv::ReaderBuilder::new().flexible(true).from_reader(text);
        let header = reader
            .byte_headers()
            .unwrap()
            .iter()
            .map(|h| String::from_utf8_lossy(h).trim().to_string())
            .collect();
        let rows = reader
            .byte_records()
            .map(|r| {
                let r = r.unwrap();
                (0..6)
                    .map(|i| {
                        r.get(i)
                            .and_then(|b| std::str::from_utf8(b).ok())
                            .map(String::from)
                    })
                    .collect()
            })
            .collect();
        (header, rows)
    }

    #[test]
    fn inflated_on_a_thread_reads_the_same_bytes_and_errors() {
        let bytes: Vec<u8> = (0..3 * INFLATED_BLOCK_BYTES + 17)
            .map(|i| i as u8)
            .collect();
        let mut read = Vec::new();
        Inflated::spawn(std::io::Cursor::new(bytes.clone()))
            .read_to_end(&mut read)
            .unwrap();
        assert_eq!(read, bytes);
        // An error of the source reaches the reader, after the bytes before it.
        let failing = std::io::Cursor::new(vec![7u8; 10]).chain(FailingRead);
        let mut inflated = Inflated::spawn(failing);
        let mut first = [0u8; 10];
        inflated.read_exact(&mut first).unwrap();
        let e = inflated.read(&mut first).unwrap_err();
        assert_eq!(e.to_string(), "corrupt deflate stream");
    }

    struct FailingRead;

    impl Read for FailingRead {
        fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("corrupt deflate stream"))
        }
    }

    #[test]
    fn plain_blocks_and_the_csv_reader_read_the_same_rows() {
        let long_cell = "7".repeat(3 * crate::batch::fast::PLAIN_LINE_BYTES);
        let many: String = (0..40_000).map(|k| format!("{k},b{k}, {k}.5 \n")).collect();
        let cases: Vec<Vec<u8>> = vec![
            b"t,a,b\n1,2,3\n4,5,6\n".to_vec(),
            // No final line feed, CRLF, blank and white-space lines, short and long rows.
            b" t , a ,b\r\n1,2,3\r\n\r\n\n  \n4,5\n7,8,9,10,11\n12".to_vec(),
            // A byte-order mark, a quoted header.
            b"\xEF\xBB\xBFt,a\n1,2\n".to_vec(),
            b"\"t\",a\n1,\"2,5\"\n".to_vec(),
            // Blank lines before the header; an empty file; a header alone.
            b"\n\nt,a\n1,2\n".to_vec(),
            b"".to_vec(),
            b"t,a".to_vec(),
            // A lone carriage return ends a row; a cell that is not UTF-8.
            b"t,a\n1,2\r3,4\n5,\xFF\n".to_vec(),
            // Plain blocks, then a quoted cell with a line break, then plain again.
            format!("t,a,b\n{many}x,\"q\nq\",y\n{many}").into_bytes(),
            // A line longer than a plain line may be.
            format!("t,a\n1,2\n{long_cell},3\n4,5\n").into_bytes(),
        ];
        for text in cases {
            assert_eq!(
                through_blocks(&text),
                through_csv_reader(&text),
                "blocks: {:?}",
                String::from_utf8_lossy(&text[..text.len().min(80)])
            );
            assert_eq!(
                through_table(&text),
                through_csv_reader(&text),
                "{:?}",
                String::from_utf8_lossy(&text[..text.len().min(80)])
            );
        }
    }
}
