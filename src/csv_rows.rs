//! CSV rows read with memory bounded by the rows themselves, and row-level problems
//! reported instead of ending the read.
//!
//! The `csv` crate grows one buffer to the longest row and keeps it: a 1 GB cell costs
//! gigabytes, and a copy of the grown record per row costs that again per row. Here a
//! row's bytes go into a buffer capped at [`MAX_ROW_BYTES`]: a longer row (or one with
//! more than [`MAX_FIELDS`] fields) is read to its end, its bytes dropped, and returned
//! as a [`RowError`] so that the caller can give it a status and go on.
//!
//! Every row also carries the lines it spans ([`RowSpan`]). A record spans several lines
//! only when a quoted field holds line breaks; one stray `"` makes the rest of the file a
//! single field, so a row over many lines gets a warning naming the line where its quote
//! opened ([`RowSpan::quote_warning`]).
//!
//! The dialect is the `csv` crate's default: `,` between fields, `"` quotes with `""`
//! inside, `\n`, `\r\n` or `\r` ends a row, blank lines are skipped, a UTF-8 byte-order
//! mark is dropped; optionally lines starting with a comment byte are skipped and fields
//! are trimmed of ASCII white space.
//!
//! Most rows are plain: no quote and no carriage return before the line feed that ends
//! them, inside the input's buffer. Such a row is split at its commas here, eight bytes
//! at a time, without the CSV parser ([`Row::plain_line`]); any other row goes through
//! `csv_core`. Both give the same fields and spans (tested against each other and
//! against the `csv` crate).

use crate::error::shown_text;
use std::fmt;
use std::io::{self, BufRead};

/// Longest row kept, in bytes of its fields (1 MiB): far beyond any real row of the
/// batch, trajectory or aircraft files, small enough to never matter for memory.
pub const MAX_ROW_BYTES: usize = 1 << 20;

/// Most fields kept in one row.
pub const MAX_FIELDS: usize = 1 << 16;

/// A row spanning more lines than this gets a quote warning.
pub const QUOTE_WARNING_LINES: u64 = 4;

/// A row holding more bytes than this (64 KiB) gets a quote warning.
pub const QUOTE_WARNING_BYTES: u64 = 1 << 16;

/// Where a row was in the input. Lines are counted by `\n`, as editors do: a lone `\r`
/// ends a row but not a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowSpan {
    /// Line of the row's first byte (lines count from 1).
    pub first_line: u64,
    /// Line of its last byte (the same unless a quoted field holds line breaks).
    pub last_line: u64,
    /// Bytes of input the row took, delimiters and quotes included.
    pub bytes: u64,
}

impl RowSpan {
    /// Lines the row spans.
    pub fn lines(&self) -> u64 {
        self.last_line - self.first_line + 1
    }

    /// "line 7" or "lines 7 to 12".
    pub fn describe(&self) -> String {
        if self.first_line == self.last_line {
            format!("line {}", self.first_line)
        } else {
            format!("lines {} to {}", self.first_line, self.last_line)
        }
    }

    /// A warning when the row looks like the work of a stray quote: it spans more than
    /// [`QUOTE_WARNING_LINES`] lines or holds more than [`QUOTE_WARNING_BYTES`] bytes.
    pub fn quote_warning(&self) -> Option<String> {
        if self.lines() > QUOTE_WARNING_LINES {
            Some(format!(
                "the row starting on line {} runs to line {} ({} lines): a quoted field \
                 opened on line {} holds the line breaks after it; check that line for a \
                 stray '\"'",
                self.first_line,
                self.last_line,
                self.lines(),
                self.first_line
            ))
        } else if self.bytes > QUOTE_WARNING_BYTES {
            Some(format!(
                "the row on line {} is {} bytes long: check it for a stray '\"' (a quoted \
                 field runs to the next '\"')",
                self.first_line, self.bytes
            ))
        } else {
            None
        }
    }
}

/// A row that was read to its end but not kept.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RowError {
    /// Its fields hold more than [`MAX_ROW_BYTES`] bytes.
    TooLong { span: RowSpan },
    /// It has more than [`MAX_FIELDS`] fields.
    TooManyFields { span: RowSpan, fields: u64 },
    /// Field `field` (counted from 0) is not UTF-8 text (text rows only).
    NotUtf8 { span: RowSpan, field: usize },
}

impl RowError {
    /// Where the row was.
    pub fn span(&self) -> RowSpan {
        match self {
            RowError::TooLong { span }
            | RowError::TooManyFields { span, .. }
            | RowError::NotUtf8 { span, .. } => *span,
        }
    }
}

impl fmt::Display for RowError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let span = self.span();
        match self {
            RowError::TooLong { .. } => write!(
                f,
                "the row on {} is {} bytes long (at most {} bytes = 1 MiB are read): not read",
                span.describe(),
                span.bytes,
                MAX_ROW_BYTES
            )?,
            RowError::TooManyFields { fields, .. } => write!(
                f,
                "the row on {} has {fields} fields (at most {MAX_FIELDS} are read): not read",
                span.describe()
            )?,
            RowError::NotUtf8 { field, .. } => write!(
                f,
                "field {} of the row on {} is not UTF-8 text",
                field + 1,
                span.describe()
            )?,
        }
        if let Some(w) = span.quote_warning() {
            write!(f, " ({w})")?;
        }
        Ok(())
    }
}

impl std::error::Error for RowError {}

/// Reads the cell `text` of column `name` as a number. The error names the column and
/// shows the cell ([`shown_text`]); a number beyond the range of `f64` (which `parse`
/// would turn into infinity) is an error of its own. "inf" and "NaN" written out read as
/// such: the model's checks reject them with the allowed range.
pub fn cell_number(name: &str, text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_infinite() && !is_infinity_literal(text) => Err(format!(
            "{name} = {} is too large to be represented (beyond ±1.8e308)",
            shown_text(text)
        )),
        Ok(x) => Ok(x),
        Err(_) => Err(format!("{name} = {} is not a number", shown_text(text))),
    }
}

/// "inf", "+Infinity", … as `f64::from_str` accepts them.
fn is_infinity_literal(text: &str) -> bool {
    let t = text.strip_prefix(['+', '-']).unwrap_or(text);
    t.eq_ignore_ascii_case("inf") || t.eq_ignore_ascii_case("infinity")
}

/// What one read gave.
pub type RowResult = Result<RowSpan, RowError>;

/// Reads CSV rows from a buffered input, one at a time, into a caller's record.
pub struct CsvRows<R> {
    input: R,
    parser: csv_core::Reader,
    comment: Option<u8>,
    trim: bool,
    /// The fields of the row being read, end to end (capped at `MAX_ROW_BYTES`).
    data: Vec<u8>,
    /// End of each field in `data` (the first `field_count`).
    ends: Vec<usize>,
    field_count: usize,
    /// Line breaks (`\n`) consumed so far.
    newlines: u64,
    /// Whether anything was read yet (the byte-order mark is looked for then).
    started: bool,
    /// Whether the row just read is plain: `data` holds its line as it was (commas
    /// between the fields), not the parser's fields end to end.
    plain: bool,
    /// Whether plain rows may skip the parser (off only to test the two paths).
    plain_rows: bool,
}

/// The fields of the row just read ([`CsvRows::row`]), borrowed from the reader.
#[derive(Clone, Copy)]
pub struct Row<'a> {
    data: &'a [u8],
    ends: &'a [usize],
    /// Bytes between a field's end and the next one's start (1 for the comma of a plain
    /// row, 0 for the parser's fields end to end).
    gap: usize,
    trim: bool,
}

impl<'a> Row<'a> {
    /// Fields in the row.
    #[inline]
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// Whether the row has no field (only a row that was not read).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// Field `i` (trimmed if the reader trims), `None` past the row's end.
    #[inline]
    pub fn get(&self, i: usize) -> Option<&'a [u8]> {
        let end = *self.ends.get(i)?;
        let start = match i {
            0 => 0,
            _ => self.ends[i - 1] + self.gap,
        };
        let field = &self.data[start..end];
        Some(if self.trim { field.trim_ascii() } else { field })
    }

    /// The fields in order.
    pub fn iter(&self) -> impl Iterator<Item = &'a [u8]> + '_ {
        (0..self.len()).map(|i| self.get(i).unwrap_or_default())
    }

    /// The row's line without its line break, when the row is plain and not trimmed:
    /// its fields joined by commas, none of them holding a comma, a quote or a line
    /// break (so the line is also how a CSV writer writes these fields).
    #[inline]
    pub fn plain_line(&self) -> Option<&'a [u8]> {
        match (self.gap, self.trim, self.ends.last()) {
            (1, false, Some(&end)) => Some(&self.data[..end]),
            _ => None,
        }
    }
}

impl<R: BufRead> CsvRows<R> {
    /// A reader of `input` with the default dialect, no comments, no trimming.
    pub fn new(input: R) -> Self {
        CsvRows {
            input,
            parser: csv_core::Reader::new(),
            comment: None,
            trim: false,
            data: vec![0; 1024],
            ends: vec![0; 32],
            field_count: 0,
            newlines: 0,
            started: false,
            plain: false,
            plain_rows: true,
        }
    }

    /// Every row through the CSV parser (to test the plain rows against it).
    #[cfg(test)]
    fn parser_only(mut self) -> Self {
        self.plain_rows = false;
        self
    }

    /// Reads the next row; its fields are then [`row`](Self::row). `Ok(None)` at the
    /// end of the input; `Ok(Some(Err(_)))` for a row that was too large (then the row
    /// has no field); `Err` only when the input cannot be read.
    pub fn next_row(&mut self) -> io::Result<Option<RowResult>> {
        self.read_row()
    }

    /// The fields of the row just read.
    #[inline]
    pub fn row(&self) -> Row<'_> {
        Row {
            data: &self.data,
            ends: &self.ends[..self.field_count],
            gap: usize::from(self.plain),
            trim: self.trim,
        }
    }

    /// Skip lines whose first byte is `comment` (between rows, not inside a quote).
    pub fn comment(mut self, comment: Option<u8>) -> Self {
        self.comment = comment;
        self
    }

    /// Trim ASCII white space around every field.
    pub fn trim(mut self, trim: bool) -> Self {
        self.trim = trim;
        self
    }

    /// Reads the next row into `record` (its fields as bytes). `Ok(None)` at the end of
    /// the input; `Ok(Some(Err(_)))` for a row that was too large (then `record` is
    /// empty); `Err` only when the input cannot be read.
    pub fn next_byte_row(&mut self, record: &mut csv::ByteRecord) -> io::Result<Option<RowResult>> {
        record.clear();
        let Some(row) = self.read_row()? else {
            return Ok(None);
        };
        if row.is_ok() {
            for field in self.fields() {
                record.push_field(field);
            }
        }
        Ok(Some(row))
    }

    /// As [`next_byte_row`](Self::next_byte_row), for text: a field that is not UTF-8
    /// makes the row a [`RowError::NotUtf8`].
    pub fn next_text_row(
        &mut self,
        record: &mut csv::StringRecord,
    ) -> io::Result<Option<RowResult>> {
        record.clear();
        let Some(row) = self.read_row()? else {
            return Ok(None);
        };
        let span = match row {
            Ok(span) => span,
            Err(e) => return Ok(Some(Err(e))),
        };
        for (field, bytes) in self.fields().enumerate() {
            match std::str::from_utf8(bytes) {
                Ok(text) => record.push_field(text),
                Err(_) => {
                    record.clear();
                    return Ok(Some(Err(RowError::NotUtf8 { span, field })));
                }
            }
        }
        Ok(Some(Ok(span)))
    }

    /// The fields of the row just read (trimmed if asked).
    fn fields(&self) -> impl Iterator<Item = &[u8]> {
        let row = self.row();
        (0..row.len()).map(move |i| row.get(i).unwrap_or_default())
    }

    /// Skips blank lines and comment lines before a row.
    fn skip_to_row(&mut self) -> io::Result<()> {
        loop {
            let buf = self.input.fill_buf()?;
            match buf.first() {
                Some(b'\n') => {
                    self.newlines += 1;
                    self.input.consume(1);
                }
                Some(b'\r') => self.input.consume(1),
                Some(&c) if Some(c) == self.comment => loop {
                    // Skip through the end of the comment line, buffer by buffer.
                    let buf = self.input.fill_buf()?;
                    if buf.is_empty() {
                        return Ok(());
                    }
                    match buf.iter().position(|&b| b == b'\n') {
                        Some(i) => {
                            self.newlines += 1;
                            self.input.consume(i + 1);
                            break;
                        }
                        None => {
                            let n = buf.len();
                            self.input.consume(n);
                        }
                    }
                },
                _ => return Ok(()),
            }
        }
    }

    /// Reads one row into `data`/`ends`; `None` at the end of the input.
    fn read_row(&mut self) -> io::Result<Option<RowResult>> {
        self.field_count = 0;
        let first_read = !self.started;
        if first_read {
            // A UTF-8 byte-order mark at the very start is dropped here, not by the
            // parser, which would also drop one after the blank lines skipped above it.
            self.started = true;
            if self.input.fill_buf()?.starts_with(b"\xef\xbb\xbf") {
                self.input.consume(3);
            }
        }
        self.skip_to_row()?;
        self.plain = false;
        // The first row goes through the parser: it must see the input's start.
        if !first_read && self.plain_rows {
            if let Some(span) = self.read_plain_row()? {
                return Ok(Some(Ok(span)));
            }
        }
        let first_line = self.newlines + 1;
        let (mut nout, mut nend) = (0usize, 0usize);
        let (mut bytes, mut row_newlines, mut fields) = (0u64, 0u64, 0u64);
        let (mut too_long, mut too_many) = (false, false);
        let mut ends_with_newline = false;
        let mut parser_fed = !first_read;
        loop {
            let mut input = self.input.fill_buf()?;
            if !parser_fed {
                // The parser's first input is one byte, too short for it to see a mark.
                input = &input[..input.len().min(1)];
                parser_fed = true;
            }
            let input_empty = input.is_empty();
            let (result, nin, out, end) =
                self.parser
                    .read_record(input, &mut self.data[nout..], &mut self.ends[nend..]);
            let consumed = &input[..nin];
            let breaks = consumed.iter().filter(|&&b| b == b'\n').count() as u64;
            if let Some(&last) = consumed.last() {
                ends_with_newline = last == b'\n';
            }
            self.input.consume(nin);
            self.newlines += breaks;
            row_newlines += breaks;
            bytes += nin as u64;
            nout += out;
            nend += end;
            fields += end as u64;
            use csv_core::ReadRecordResult as R;
            match result {
                R::InputEmpty if input_empty => break,
                R::InputEmpty => {}
                R::OutputFull => {
                    if self.data.len() >= MAX_ROW_BYTES {
                        // Read on to the row's end, dropping its bytes.
                        too_long = true;
                        nout = 0;
                    } else {
                        let len = (self.data.len() * 2).min(MAX_ROW_BYTES);
                        self.data.resize(len, 0);
                    }
                }
                R::OutputEndsFull => {
                    if self.ends.len() >= MAX_FIELDS {
                        too_many = true;
                        nend = 0;
                    } else {
                        let len = (self.ends.len() * 2).min(MAX_FIELDS);
                        self.ends.resize(len, 0);
                    }
                }
                R::Record => break,
                R::End => return Ok(None),
            }
        }
        if bytes == 0 {
            return Ok(None);
        }
        // The line break that ends the row is not part of it.
        let inside = row_newlines - u64::from(ends_with_newline && row_newlines > 0);
        let span = RowSpan {
            first_line,
            last_line: first_line + inside,
            bytes,
        };
        if too_long {
            return Ok(Some(Err(RowError::TooLong { span })));
        }
        if too_many {
            return Ok(Some(Err(RowError::TooManyFields { span, fields })));
        }
        self.field_count = nend;
        Ok(Some(Ok(span)))
    }

    /// Reads the row at the start of the input's buffer if it is plain: its line ends
    /// in the buffer, with `\n` or `\r`, and holds no quote (the parser would read it
    /// as its text split at the commas, and end it at the same byte). `None`, with
    /// nothing consumed, for any other row. The line is scanned eight bytes at a time:
    /// the commas found by `bytes_equal`, and a word with any byte below `#` (the
    /// quote, the line breaks, but also spaces) looked at byte by byte.
    fn read_plain_row(&mut self) -> io::Result<Option<RowSpan>> {
        let buf = self.input.fill_buf()?;
        // A line longer than this goes to the parser, which enforces the limits.
        let limit = buf.len().min(MAX_ROW_BYTES / 2).min(MAX_FIELDS / 2);
        let ends = &mut self.ends;
        if ends.len() < limit + 1 {
            ends.resize(limit + 1, 0);
        }
        let scan = &buf[..limit];
        let mut nend = 0;
        let mut i = 0;
        let end = 'scan: loop {
            while i + 8 <= scan.len() {
                let word = u64::from_le_bytes(scan[i..i + 8].try_into().unwrap_or([0; 8]));
                if bytes_below(word, b'#') != 0 {
                    break;
                }
                let mut commas = bytes_equal(word, b',');
                while commas != 0 {
                    ends[nend] = i + commas.trailing_zeros() as usize / 8;
                    nend += 1;
                    commas &= commas - 1;
                }
                i += 8;
            }
            // Byte by byte, to the end of the word.
            let stop = (i + 8).min(scan.len());
            if i >= stop {
                return Ok(None);
            }
            while i < stop {
                match scan[i] {
                    b',' => {
                        ends[nend] = i;
                        nend += 1;
                    }
                    b'"' => return Ok(None),
                    b'\n' | b'\r' => break 'scan i,
                    _ => {}
                }
                i += 1;
            }
        };
        ends[nend] = end;
        let line_feed = buf[end] == b'\n';
        if self.data.len() < end {
            self.data.resize(end.next_power_of_two(), 0);
        }
        self.data[..end].copy_from_slice(&buf[..end]);
        self.input.consume(end + 1);
        self.field_count = nend + 1;
        self.plain = true;
        let first_line = self.newlines + 1;
        self.newlines += u64::from(line_feed);
        Ok(Some(RowSpan {
            first_line,
            last_line: first_line,
            bytes: end as u64 + 1,
        }))
    }
}

const ONES: u64 = 0x0101_0101_0101_0101;
const HIGH: u64 = 0x8080_8080_8080_8080;

/// The high bit of each byte of `word` that equals `b`, the others zero (exact: the low
/// seven bits are added apart from the high one, so no carry crosses a byte).
#[inline(always)]
fn bytes_equal(word: u64, b: u8) -> u64 {
    const LOW7: u64 = 0x7f7f_7f7f_7f7f_7f7f;
    let x = word ^ (ONES * u64::from(b));
    !(((x & LOW7) + LOW7) | x) & HIGH
}

/// Nonzero exactly when some byte of `word` is below `n` (at most 128); which bits are
/// set is not exact (a borrow may mark a byte above the first one below `n`).
#[inline(always)]
fn bytes_below(word: u64, n: u8) -> u64 {
    word.wrapping_sub(ONES * u64::from(n)) & !word & HIGH
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(
        text: &[u8],
        comment: Option<u8>,
        trim: bool,
    ) -> Vec<Result<(Vec<String>, RowSpan), RowError>> {
        let mut reader = CsvRows::new(text).comment(comment).trim(trim);
        let mut record = csv::ByteRecord::new();
        let mut out = Vec::new();
        while let Some(row) = reader.next_byte_row(&mut record).unwrap() {
            out.push(row.map(|span| {
                let fields = record
                    .iter()
                    .map(|f| String::from_utf8_lossy(f).into_owned())
                    .collect();
                (fields, span)
            }));
        }
        out
    }

    fn span(first_line: u64, last_line: u64, bytes: u64) -> RowSpan {
        RowSpan {
            first_line,
            last_line,
            bytes,
        }
    }

    #[test]
    fn rows_fields_and_lines() {
        let text = b"a,b\n\n# note\n 1 ,\"x,\ny\"\r\n2,3";
        let got = rows(text, Some(b'#'), true);
        assert_eq!(got.len(), 3);
        assert_eq!(got[0], Ok((vec!["a".into(), "b".into()], span(1, 1, 4))));
        // The quoted field spans lines 4 and 5; the row is 11 bytes up to its '\r'.
        assert_eq!(
            got[1],
            Ok((vec!["1".into(), "x,\ny".into()], span(4, 5, 11)))
        );
        assert_eq!(got[2], Ok((vec!["2".into(), "3".into()], span(6, 6, 3))));
        // The same fields as the csv crate reads (with its comment and trim options).
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(&text[..]);
        let want: Vec<Vec<String>> = reader
            .records()
            .map(|r| r.unwrap().iter().map(str::to_string).collect())
            .collect();
        let fields: Vec<Vec<String>> = got.into_iter().map(|r| r.unwrap().0).collect();
        assert_eq!(fields, want);
    }

    #[test]
    fn the_same_fields_as_the_csv_crate_on_awkward_input() {
        // A byte-order mark at the start is dropped, one after a blank line is data
        // (found by the csv_rows fuzz target); lone '\r' ends rows; quotes mid-field.
        for text in [
            &b"\xef\xbb\xbfa,b\n1,2\n"[..],
            b"\r\xef\xbb\xbftime_s,flight_level\n0, 350\n",
            b"\n\n\xef\xbb\xbfx\n",
            b"a\rb\r\n\rc,\"d\"e\"\",f",
            b"\"unterminated,\n1,2",
            b"",
            b"\xef\xbb",
        ] {
            let ours: Vec<Vec<String>> = rows(text, None, false)
                .into_iter()
                .map(|r| r.unwrap().0)
                .collect();
            let theirs: Vec<Vec<String>> = csv::ReaderBuilder::new()
                .has_headers(false)
                .flexible(true)
                .from_reader(text)
                .byte_records()
                .map(|r| {
                    r.unwrap()
                        .iter()
                        .map(|f| String::from_utf8_lossy(f).into_owned())
                        .collect()
                })
                .collect();
            assert_eq!(ours, theirs, "{}", String::from_utf8_lossy(text));
        }
    }

    /// A row's fields and span, or its error.
    type ReadRow = Result<(Vec<Vec<u8>>, RowSpan), RowError>;

    /// Every row of `reader`.
    fn all_rows<R: BufRead>(mut reader: CsvRows<R>) -> Vec<ReadRow> {
        let mut out = Vec::new();
        while let Some(row) = reader.next_row().unwrap() {
            let fields: Vec<Vec<u8>> = reader.row().iter().map(<[u8]>::to_vec).collect();
            if let Some(line) = reader.row().plain_line() {
                assert_eq!(line, fields.join(&b","[..]));
            }
            out.push(row.map(|span| (fields, span)));
        }
        out
    }

    #[test]
    fn plain_rows_read_as_the_parser_reads_them() {
        // Random bytes rich in separators, quotes, line breaks, spaces and comment
        // bytes, read through small and large buffers (rows cut at a buffer's end),
        // with and without comments and trimming: the same fields and spans.
        let alphabet = b"a1,,,\"\r\n\n  #\xff\xef\xbb\xbf.-";
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut plain_seen = 0;
        for case in 0..20_000 {
            let len = (next() % 120) as usize;
            let text: Vec<u8> = (0..len)
                .map(|_| match next() % 4 {
                    0 => alphabet[(next() % alphabet.len() as u64) as usize],
                    _ => b"0123456789,"[(next() % 11) as usize],
                })
                .collect();
            let comment = (case % 3 == 0).then_some(b'#');
            let trim = case % 5 == 0;
            for capacity in [3, 16, 1 << 16] {
                let fast = CsvRows::new(io::BufReader::with_capacity(capacity, &text[..]))
                    .comment(comment)
                    .trim(trim);
                let slow = CsvRows::new(io::BufReader::with_capacity(capacity, &text[..]))
                    .comment(comment)
                    .trim(trim)
                    .parser_only();
                let (a, b) = (all_rows(fast), all_rows(slow));
                assert_eq!(
                    a,
                    b,
                    "{:?} capacity {capacity}",
                    String::from_utf8_lossy(&text)
                );
            }
            let mut reader = CsvRows::new(&text[..]);
            while reader.next_row().unwrap().is_some() {
                plain_seen += usize::from(reader.row().plain_line().is_some());
            }
        }
        assert!(plain_seen > 10_000, "{plain_seen}");
        // Tricky lines, each with the csv crate's fields.
        for text in [
            &b"h\na,b,c\r\n,,\r\n\"q\",x\n1,\"2\"\"\",3\n,\n\n\n1\r2\r\n"[..],
            b"h\n1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16\n\xff\xfe,\xc3\xa9\n",
            b"h\n   ,  a  ,\t\n#x,y\nlast,row",
        ] {
            let ours: Vec<Vec<Vec<u8>>> = all_rows(CsvRows::new(text))
                .into_iter()
                .map(|r| r.unwrap().0)
                .collect();
            let theirs: Vec<Vec<Vec<u8>>> = csv::ReaderBuilder::new()
                .has_headers(false)
                .flexible(true)
                .from_reader(text)
                .byte_records()
                .map(|r| r.unwrap().iter().map(<[u8]>::to_vec).collect())
                .collect();
            assert_eq!(ours, theirs, "{}", String::from_utf8_lossy(text));
        }
    }

    #[test]
    fn a_huge_row_is_an_error_and_the_rows_after_it_are_read() {
        // A 3 MiB cell in the first data row, then short rows.
        let mut text = b"time_s,x\n0,".to_vec();
        text.extend(std::iter::repeat_n(b'7', 3 << 20));
        text.extend(b"\n1,2\n2,3\n");
        let mut reader = CsvRows::new(&text[..]);
        let mut record = csv::ByteRecord::new();
        assert!(reader.next_byte_row(&mut record).unwrap().unwrap().is_ok());
        let e = reader
            .next_byte_row(&mut record)
            .unwrap()
            .unwrap()
            .unwrap_err();
        assert_eq!(
            e,
            RowError::TooLong {
                span: span(2, 2, (3 << 20) + 3)
            }
        );
        assert!(
            e.to_string().contains("line 2 is 3145731 bytes long"),
            "{e}"
        );
        assert_eq!(record.len(), 0);
        // Memory stayed at the cap, not at the row.
        assert!(reader.data.len() <= MAX_ROW_BYTES);
        assert!(reader.next_byte_row(&mut record).unwrap().unwrap().is_ok());
        assert_eq!(record.iter().collect::<Vec<_>>(), [b"1", b"2"]);
        assert!(reader.next_byte_row(&mut record).unwrap().unwrap().is_ok());
        assert!(reader.next_byte_row(&mut record).unwrap().is_none());
    }

    #[test]
    fn too_many_fields_and_not_utf8_are_row_errors() {
        let mut text = vec![b','; MAX_FIELDS + 10];
        text.extend(b"\n\xff,1\nok,1\n");
        let mut reader = CsvRows::new(&text[..]);
        let mut record = csv::StringRecord::new();
        let e = reader
            .next_text_row(&mut record)
            .unwrap()
            .unwrap()
            .unwrap_err();
        assert!(
            matches!(e, RowError::TooManyFields { fields, .. } if fields == MAX_FIELDS as u64 + 11),
            "{e:?}"
        );
        let e = reader
            .next_text_row(&mut record)
            .unwrap()
            .unwrap()
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "field 1 of the row on line 2 is not UTF-8 text"
        );
        assert!(reader.next_text_row(&mut record).unwrap().unwrap().is_ok());
        assert_eq!(&record[0], "ok");
    }

    #[test]
    fn numbers_too_long_or_too_large_are_named() {
        assert_eq!(cell_number("mach", "0.78"), Ok(0.78));
        assert_eq!(cell_number("mach", "-inf"), Ok(f64::NEG_INFINITY));
        // 400 digits: parse gives infinity, which must not read as "inf".
        let digits = "9".repeat(400);
        let e = cell_number("flight_level", &digits).unwrap_err();
        assert_eq!(
            e,
            format!(
                "flight_level = '{}…' (400 characters) is too large to be represented \
                 (beyond ±1.8e308)",
                "9".repeat(24)
            )
        );
        assert_eq!(
            cell_number("mass_kg", "1e999").unwrap_err(),
            "mass_kg = '1e999' is too large to be represented (beyond ±1.8e308)"
        );
        let e = cell_number("mass_kg", &"x".repeat(1000)).unwrap_err();
        assert!(
            e.ends_with("(1000 characters) is not a number") && e.len() < 80,
            "{e}"
        );
        assert_eq!(
            cell_number("m", "abc").unwrap_err(),
            "m = 'abc' is not a number"
        );
    }

    #[test]
    fn a_stray_quote_is_named_by_its_line() {
        let mut text = String::from("a,b\n1,2\n3,\"4\n");
        for i in 0..19 {
            text.push_str(&format!("{i},{i}\n"));
        }
        let got = rows(text.as_bytes(), None, false);
        // The quote on line 3 swallows the 19 lines after it: one row.
        assert_eq!(got.len(), 3);
        let (_, s) = got[2].clone().unwrap();
        assert_eq!((s.first_line, s.last_line), (3, 22));
        let w = s.quote_warning().unwrap();
        assert!(
            w.contains("opened on line 3") && w.contains("(20 lines)"),
            "{w}"
        );
        assert_eq!(got[1].clone().unwrap().1.quote_warning(), None);
        // A huge row on one line warns too.
        let long = format!("\"{}\"\n", "x".repeat(70_000));
        let (_, s) = rows(long.as_bytes(), None, false)[0].clone().unwrap();
        assert!(s.quote_warning().unwrap().contains("line 1 is 70003 bytes"));
    }
}
