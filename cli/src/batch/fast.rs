//! The fast path of `psmodel batch`: plain lines in blocks, evaluated through the batch
//! kernel, written without the CSV writer, blocks on every core; the same bytes as
//! the CSV reader and writer give (tested against `process_records`).

use super::{process_from, Columns, OUTPUT_COLUMNS};
use crate::number::write_f64;
use psmodel::batch::{evaluate_rows, BatchRows, Chunk};
use psmodel::{Aircraft, AircraftDatabase, FlightState, ModelError, ModelOptions};
use std::io::{BufRead, BufReader, Cursor, Read, Write};

/// Bytes read per block (then up to the end of the line).
pub(super) const BLOCK_BYTES: usize = 1 << 20;

/// A reader whose `seek` does nothing: lets the CSV reader continue at a position the
/// fast path reached (`csv::Reader::seek_raw` sets the position it reports).
pub struct NoSeek<R>(pub R);

impl<R: Read> Read for NoSeek<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        self.0.read(buf)
    }
}

impl<R> std::io::Seek for NoSeek<R> {
    fn seek(&mut self, _: std::io::SeekFrom) -> std::io::Result<u64> {
        Ok(0)
    }
}

/// Whether a block can be read without the CSV reader: valid UTF-8, no quote, and a
/// carriage return only before a line feed.
fn plain(block: &[u8]) -> bool {
    if block.contains(&b'"') || std::str::from_utf8(block).is_err() {
        return false;
    }
    let mut rest = block;
    while let Some(i) = rest.iter().position(|&b| b == b'\r') {
        if rest.get(i + 1) != Some(&b'\n') {
            return false;
        }
        rest = &rest[i + 1..];
    }
    true
}

/// Reads the next block: about `BLOCK_BYTES`, ending after a line feed (or at the end
/// of the input).
fn read_block(input: &mut impl BufRead, block: &mut Vec<u8>) -> std::io::Result<()> {
    block.clear();
    while block.len() < BLOCK_BYTES {
        let available = input.fill_buf()?;
        if available.is_empty() {
            return Ok(());
        }
        let take = available.len().min(BLOCK_BYTES - block.len());
        block.extend_from_slice(&available[..take]);
        input.consume(take);
    }
    input.read_until(b'\n', block)?;
    Ok(())
}

/// Where the CSV reader would be after a block: lines and records counted as it does.
#[derive(Default, Clone, Copy)]
struct Counts {
    rows: usize,
    ok: usize,
    lines: u64,
}

pub fn process(
    db: &AircraftDatabase,
    options: &ModelOptions,
    input: impl Read,
    mut output: impl Write,
) -> Result<(usize, usize), String> {
    let mut input = BufReader::with_capacity(BLOCK_BYTES, input);
    let mut header = Vec::new();
    input
        .read_until(b'\n', &mut header)
        .map_err(|e| format!("input header: {e}"))?;
    let trimmed_header = header.strip_suffix(b"\n").unwrap_or(&header);
    let trimmed_header = trimmed_header.strip_suffix(b"\r").unwrap_or(trimmed_header);
    // A header the CSV reader treats specially (blank, a byte-order mark, quotes): the
    // CSV reader for everything.
    if trimmed_header.is_empty() || header.starts_with(b"\xef\xbb\xbf") || !plain(&header) {
        return process_from(db, options, Cursor::new(header).chain(input), output, None);
    }
    let mut header_reader = csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(&header[..]);
    let headers = header_reader
        .headers()
        .map_err(|e| format!("input header: {e}"))?
        .clone();
    let columns = Columns::of(&headers)?;
    let width = headers.len();
    {
        let mut writer = csv::WriterBuilder::new()
            .flexible(true)
            .from_writer(&mut output);
        let mut out_header: Vec<&str> = headers.iter().collect();
        out_header.extend(OUTPUT_COLUMNS);
        writer
            .write_record(&out_header)
            .map_err(|e| e.to_string())?;
        writer.flush().map_err(|e| e.to_string())?;
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut blocks: Vec<Vec<u8>> = (0..threads).map(|_| Vec::new()).collect();
    let mut outs: Vec<Vec<u8>> = (0..threads).map(|_| Vec::new()).collect();
    let mut scratch: Vec<Scratch> = (0..threads).map(|_| Scratch::default()).collect();
    let mut total = Counts::default();
    let mut byte = header.len() as u64;
    loop {
        let mut filled = 0;
        let mut stop_at = None;
        for block in blocks.iter_mut() {
            read_block(&mut input, block).map_err(|e| format!("input: {e}"))?;
            if block.is_empty() {
                break;
            }
            if !plain(block) {
                stop_at = Some(filled);
                filled += 1;
                break;
            }
            filled += 1;
        }
        let plain_blocks = stop_at.unwrap_or(filled);
        let counts: Vec<Counts> = std::thread::scope(|scope| {
            let work = blocks[..plain_blocks]
                .iter()
                .zip(outs.iter_mut())
                .zip(scratch.iter_mut());
            let handles: Vec<_> = work
                .map(|((block, out), scratch)| {
                    let columns = &columns;
                    scope.spawn(move || {
                        evaluate_block(db, options, columns, width, block, out, scratch)
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
                .collect()
        });
        for (k, c) in counts.iter().enumerate() {
            output.write_all(&outs[k]).map_err(|e| e.to_string())?;
            total.rows += c.rows;
            total.ok += c.ok;
            total.lines += c.lines;
            byte += blocks[k].len() as u64;
        }
        if let Some(k) = stop_at {
            // The CSV reader from here on: it reads the header again, then goes on at
            // the position (byte, line, record) of the first line of block k.
            let mut position = csv::Position::new();
            position
                .set_byte(byte)
                .set_line(2 + total.lines)
                .set_record(1 + total.rows as u64);
            // (Block k is the last one read: reading stops at a block that is not plain.)
            let rest = Cursor::new(std::mem::take(&mut blocks[k])).chain(input);
            let resumed = Cursor::new(header).chain(rest);
            return process_from(
                db,
                options,
                resumed,
                output,
                Some((position, total.rows, total.ok)),
            );
        }
        if filled < blocks.len() || blocks[filled - 1].is_empty() {
            break;
        }
    }
    output.flush().map_err(|e| e.to_string())?;
    Ok((total.rows, total.ok))
}

/// The output columns of the evaluated rows of a block (`OUTPUT_COLUMNS` but the last
/// two), or the row's error message.
struct Written<'a> {
    states: &'a [FlightState],
    values: &'a mut Vec<Result<([f64; 7], bool), String>>,
    /// Index in `values` of `states[0]`.
    offset: usize,
}

impl BatchRows for Written<'_> {
    type Error = ModelError;
    #[inline]
    fn read_state(&mut self, row: usize, state: &mut FlightState) -> Result<(), ModelError> {
        *state = self.states[row];
        Ok(())
    }
    fn failed(&mut self, row: usize, error: ModelError) {
        self.values[self.offset + row] = Err(error.to_string());
    }
    #[inline]
    fn evaluated(&mut self, chunk: &Chunk) {
        let p = &chunk.points;
        for k in 0..chunk.len {
            if chunk.ok[k] {
                self.values[self.offset + chunk.start + k] = Ok((
                    [
                        p.lift_coefficient[k],
                        p.drag_coefficient[k],
                        p.lift_to_drag[k],
                        p.thrust_n[k],
                        p.thrust_coefficient[k],
                        p.overall_efficiency_in_service[k],
                        p.fuel_flow_kg_s[k],
                    ],
                    p.flight_idle[k],
                ));
            }
        }
    }
}

/// One row of a block: its fields, and the index of its state or why it has none.
struct Row {
    fields: std::ops::Range<usize>,
    outcome: Result<usize, String>,
}

/// The work space of one thread, kept from block to block (no allocation per block).
#[derive(Default)]
pub(super) struct Scratch {
    /// Byte ranges of the trimmed fields in the block.
    fields: Vec<(usize, usize)>,
    rows: Vec<Row>,
    states: Vec<FlightState>,
    /// The address of each state's aircraft (in the database of the call).
    aircraft: Vec<usize>,
    values: Vec<Result<([f64; 7], bool), String>>,
}

/// Evaluates the plain lines of `block` into `out`; returns the rows, the rows ok and
/// the lines (line feeds) read.
fn evaluate_block(
    db: &AircraftDatabase,
    options: &ModelOptions,
    columns: &Columns,
    width: usize,
    block: &[u8],
    out: &mut Vec<u8>,
    scratch: &mut Scratch,
) -> Counts {
    out.clear();
    // `plain` checked the block is UTF-8.
    let text = std::str::from_utf8(block).unwrap_or("");
    let mut counts = Counts {
        lines: block.iter().filter(|&&b| b == b'\n').count() as u64,
        ..Counts::default()
    };
    let Scratch {
        fields,
        rows,
        states,
        aircraft,
        values,
    } = scratch;
    fields.clear();
    rows.clear();
    states.clear();
    aircraft.clear();
    let mut last: Option<(&str, &Aircraft)> = None;
    let base = text.as_ptr() as usize;
    let field = |range: &(usize, usize)| &text[range.0..range.1];
    for line in text.split_terminator('\n') {
        let line = line.strip_suffix('\r').unwrap_or(line);
        if line.is_empty() {
            // The CSV reader skips blank lines.
            continue;
        }
        let start = fields.len();
        fields.extend(line.split(',').map(|f| {
            let f = f.trim();
            let at = f.as_ptr() as usize - base;
            (at, at + f.len())
        }));
        let row = &fields[start..];
        let outcome = if row.len() != width {
            Err(format!("row has {} fields, header has {width}", row.len()))
        } else {
            columns
                .state_of(|i| row.get(i).map(field))
                .and_then(|(code, state)| {
                    let ac = match last {
                        Some((c, a)) if c == code => a,
                        _ => {
                            let a = db.get(code).map_err(|e| e.to_string())?;
                            last = Some((code, a));
                            a
                        }
                    };
                    states.push(state);
                    aircraft.push(ac as *const Aircraft as usize);
                    Ok(states.len() - 1)
                })
        };
        rows.push(Row {
            fields: start..fields.len(),
            outcome,
        });
    }
    // The states in runs of one aircraft through the batch kernel (the numbers and
    // messages of `evaluate`, bit for bit).
    values.clear();
    values.resize(states.len(), Ok(([0.0; 7], false)));
    let mut results = Written {
        states: &[],
        values,
        offset: 0,
    };
    let mut i = 0;
    while i < states.len() {
        let mut j = i + 1;
        while j < states.len() && aircraft[j] == aircraft[i] {
            j += 1;
        }
        // SAFETY: the address is that of an aircraft of `db`, borrowed for this whole
        // function.
        let ac = unsafe { &*(aircraft[i] as *const Aircraft) };
        results.states = &states[i..j];
        results.offset = i;
        // Options were validated when read, so the call itself cannot fail.
        let _ = evaluate_rows(ac, options, j - i, &mut results);
        i = j;
    }
    let results = &*values;
    for Row {
        fields: range,
        outcome,
    } in rows.iter()
    {
        counts.rows += 1;
        let row_fields = &fields[range.clone()];
        for k in 0..width {
            if k > 0 {
                out.push(b',');
            }
            out.extend_from_slice(row_fields.get(k).map_or("", field).as_bytes());
        }
        let outcome = match outcome {
            Ok(i) => results[*i].as_ref().map_err(|e| e.clone()),
            Err(message) => Err(message.clone()),
        };
        match outcome {
            Ok((values, flight_idle)) => {
                counts.ok += 1;
                for &x in values {
                    out.push(b',');
                    if x.is_finite() {
                        // The text of `csv_number` (`{}`), faster.
                        write_f64(out, x);
                    }
                }
                out.extend_from_slice(if *flight_idle {
                    b",true,ok\n"
                } else {
                    b",false,ok\n"
                });
            }
            Err(message) => {
                for _ in 0..OUTPUT_COLUMNS.len() {
                    out.push(b',');
                }
                write_text_field(out, &message);
                out.push(b'\n');
            }
        }
    }
    counts
}

/// A text field as the CSV writer writes it: quoted (quotes doubled) when it holds a
/// comma, a quote or a line break.
fn write_text_field(out: &mut Vec<u8>, text: &str) {
    if text
        .bytes()
        .any(|b| matches!(b, b',' | b'"' | b'\r' | b'\n'))
    {
        out.push(b'"');
        for b in text.bytes() {
            if b == b'"' {
                out.push(b'"');
            }
            out.push(b);
        }
        out.push(b'"');
    } else {
        out.extend_from_slice(text.as_bytes());
    }
}
