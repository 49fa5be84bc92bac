//! The fast path of `psmodel batch`: plain lines in blocks, evaluated through the batch
//! kernel, written without the CSV writer, blocks on several threads. A block that is
//! not plain goes through the CSV reader and writer, which keep their bounds
//! (`psmodel::csv_rows`): a line of any length costs a bounded block here and a bounded
//! row there. The output is the bytes of `process_records` (tested).

use super::{Counts, Table, OUTPUT_COLUMNS};
use crate::common::{bytes_equal, write_csv_field};
use crate::number::LineBuffer;
use memchr::{memchr, memchr_iter};
use psmodel::batch::{evaluate_rows, BatchRows, Chunk};
use psmodel::csv_rows::CsvRows;
use psmodel::{Aircraft, AircraftDatabase, FlightState, ModelError, ModelOptions};
use std::cell::Cell;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::sync::{mpsc, Mutex};

/// Bytes read per block (then to the end of its last line).
pub(super) const BLOCK_BYTES: usize = 1 << 17;

/// Lines of this many bytes or more are not plain. Far below the CSV reader's bounds (a
/// warning from 64 KiB, a row error beyond 1 MiB or 65,536 fields), so that a plain
/// line never meets them; a longer line goes to the CSV reader.
pub(crate) const PLAIN_LINE_BYTES: usize = 1 << 14;

/// Streams `input` to `output`, blocks of plain lines on up to `threads` threads.
pub fn process(
    db: &AircraftDatabase,
    options: &ModelOptions,
    threads: usize,
    input: impl Read,
    mut output: impl Write,
) -> Result<(usize, usize), String> {
    let mut input = BufReader::with_capacity(1 << 16, input);
    // The header through the CSV reader, at the input's very start (where it drops a
    // byte-order mark).
    let (header_bytes, header_lines) = (Cell::new(0), Cell::new(0));
    let table = {
        let tracked = Tracked::new(&mut input, &header_bytes, &header_lines);
        Table::read_header(db, options, &mut CsvRows::new(tracked).trim(true))?
    };
    {
        let mut writer = csv::WriterBuilder::new()
            .flexible(true)
            .from_writer(&mut output);
        table.write_header(&mut writer)?;
        writer.flush().map_err(|e| e.to_string())?;
    }
    let mut counts = Counts::default();
    // Line feeds read so far (the CSV reader's messages name lines).
    let lines = header_lines.get();
    let mut source = Source { input, lines };
    if threads <= 1 {
        serial(&table, &mut source, &mut output, &mut counts)?;
    } else {
        pipelined(&table, threads, &mut source, &mut output, &mut counts)?;
    }
    output.flush().map_err(|e| e.to_string())?;
    Ok((counts.rows, counts.ok))
}

/// The input after the header, and the line feeds read from it so far.
struct Source<R> {
    input: R,
    lines: u64,
}

/// What `Source::next_block` read.
enum Block {
    /// Plain lines, for `evaluate_block`.
    Plain,
    /// Lines for the CSV reader (`Source::through_csv_reader`).
    Odd,
    /// The end of the input.
    End,
}

impl<R: BufRead> Source<R> {
    /// Reads the next block into `block` and says what it is.
    fn next_block(&mut self, block: &mut Vec<u8>) -> Result<Block, String> {
        read_block(&mut self.input, block).map_err(super::read_error)?;
        if block.is_empty() {
            return Ok(Block::End);
        }
        Ok(match plain_lines(block) {
            Some(n) => {
                self.lines += n;
                Block::Plain
            }
            None => Block::Odd,
        })
    }

    /// An odd block (and the rest of its last row) through the CSV reader and writer.
    fn through_csv_reader<W: Write>(
        &mut self,
        table: &Table,
        block: &[u8],
        output: &mut W,
        counts: &mut Counts,
    ) -> Result<(), String> {
        self.lines +=
            through_csv_reader(table, block, &mut self.input, output, counts, self.lines)?;
        Ok(())
    }
}

/// Every block on the calling thread.
fn serial<R: BufRead, W: Write>(
    table: &Table,
    source: &mut Source<R>,
    output: &mut W,
    counts: &mut Counts,
) -> Result<(), String> {
    let (mut block, mut out, mut scratch) = (Vec::new(), Vec::new(), Scratch::default());
    loop {
        match source.next_block(&mut block)? {
            Block::End => return Ok(()),
            Block::Plain => {
                let c = evaluate_block(table, &block, &mut out, &mut scratch);
                output.write_all(&out).map_err(|e| e.to_string())?;
                counts.add(c);
            }
            Block::Odd => source.through_csv_reader(table, &block, output, counts)?,
        }
    }
}

/// A plain block handed to a worker, with the buffer for its output.
struct Job {
    seq: u64,
    block: Vec<u8>,
    out: Vec<u8>,
}

/// A block evaluated by a worker (or the worker's panic, passed on).
struct Done {
    job: Job,
    counts: std::thread::Result<Counts>,
}

/// Blocks in flight per worker: enough that a worker finding its next block waiting is
/// the rule while the calling thread reads and writes.
const BLOCKS_IN_FLIGHT_PER_WORKER: usize = 3;

/// `threads` workers evaluating plain blocks (each keeps its own `Scratch` for the
/// whole input); the calling thread only reads blocks, hands them out and writes the
/// finished ones in the input's order. A block that is not plain waits until every
/// block before it is written, then goes through the CSV reader on the calling thread.
fn pipelined<R: BufRead, W: Write>(
    table: &Table,
    threads: usize,
    source: &mut Source<R>,
    output: &mut W,
    counts: &mut Counts,
) -> Result<(), String> {
    let in_flight = BLOCKS_IN_FLIGHT_PER_WORKER * threads;
    let (job_tx, job_rx) = mpsc::channel::<Job>();
    let job_rx = Mutex::new(job_rx);
    let (done_tx, done_rx) = mpsc::channel::<Done>();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            let (job_rx, done_tx) = (&job_rx, done_tx.clone());
            scope.spawn(move || {
                let mut scratch = Scratch::default();
                loop {
                    let job = match job_rx.lock() {
                        Ok(rx) => rx.recv(),
                        Err(_) => return,
                    };
                    let Ok(mut job) = job else { return };
                    let counts = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        evaluate_block(table, &job.block, &mut job.out, &mut scratch)
                    }));
                    let failed = counts.is_err();
                    if done_tx.send(Done { job, counts }).is_err() || failed {
                        return;
                    }
                }
            });
        }
        drop(done_tx);
        let mut order = InOrder {
            done_rx,
            waiting: Vec::new(),
            free: Vec::new(),
            sent: 0,
            written: 0,
        };
        // Returning (an error, or the end) drops `job_tx`: the workers stop.
        let job_tx = job_tx;
        loop {
            if order.sent - order.written < in_flight as u64 {
                let (mut block, out) = order.free.pop().unwrap_or_default();
                match source.next_block(&mut block)? {
                    Block::End => {
                        while order.written < order.sent {
                            order.write_next(output, counts)?;
                        }
                        return Ok(());
                    }
                    Block::Plain => {
                        let seq = order.sent;
                        job_tx
                            .send(Job { seq, block, out })
                            .map_err(|_| "a batch worker stopped".to_string())?;
                        order.sent += 1;
                    }
                    Block::Odd => {
                        while order.written < order.sent {
                            order.write_next(output, counts)?;
                        }
                        source.through_csv_reader(table, &block, output, counts)?;
                        order.free.push((block, out));
                    }
                }
            } else {
                order.write_next(output, counts)?;
            }
        }
    })
}

/// The blocks the workers have finished, written in the order they were handed out.
struct InOrder {
    done_rx: mpsc::Receiver<Done>,
    /// Finished blocks that wait for an earlier one.
    waiting: Vec<Job>,
    /// Buffers (block, output) to reuse.
    free: Vec<(Vec<u8>, Vec<u8>)>,
    sent: u64,
    written: u64,
}

impl InOrder {
    /// Waits for the next block in order and writes it (with any finished ones after it).
    fn write_next<W: Write>(&mut self, output: &mut W, counts: &mut Counts) -> Result<(), String> {
        let written = self.written;
        while !self.waiting.iter().any(|j| j.seq == written) {
            let done = self
                .done_rx
                .recv()
                .map_err(|_| "the batch workers stopped".to_string())?;
            match done.counts {
                Ok(c) => counts.add(c),
                Err(panic) => std::panic::resume_unwind(panic),
            }
            self.waiting.push(done.job);
        }
        while let Some(k) = self.waiting.iter().position(|j| j.seq == self.written) {
            let job = self.waiting.swap_remove(k);
            output.write_all(&job.out).map_err(|e| e.to_string())?;
            self.written += 1;
            self.free.push((job.block, job.out));
        }
        Ok(())
    }
}

/// The rows of `block` and, if its last row runs on, the rest of that row from `input`,
/// through the CSV reader and writer, as `process_records` reads them after `lines`
/// line feeds. Returns the line feeds read.
fn through_csv_reader<R: BufRead, W: Write>(
    table: &Table,
    block: &[u8],
    input: &mut R,
    output: &mut W,
    counts: &mut Counts,
    lines: u64,
) -> Result<u64, String> {
    let (read, read_lines) = (Cell::new(0), Cell::new(0));
    // A line feed first, so that the block is not at the reader's start (where a
    // byte-order mark would be dropped); it is the reader's line 1.
    let source = (&b"\n"[..]).chain(block).chain(input);
    let mut reader = CsvRows::new(Tracked::new(source, &read, &read_lines)).trim(true);
    let mut writer = csv::WriterBuilder::new().flexible(true).from_writer(output);
    let end = 1 + block.len() as u64;
    let shift = lines as i64 - 1;
    table.record_rows(&mut reader, &mut writer, counts, shift, || {
        read.get() >= end
    })?;
    writer.flush().map_err(|e| e.to_string())?;
    Ok(read_lines.get() - 1)
}

/// A reader that counts the bytes and line feeds taken from it into cells the caller
/// keeps (the CSV reader owns the reader).
struct Tracked<'c, R> {
    inner: R,
    bytes: &'c Cell<u64>,
    lines: &'c Cell<u64>,
}

impl<'c, R> Tracked<'c, R> {
    fn new(inner: R, bytes: &'c Cell<u64>, lines: &'c Cell<u64>) -> Self {
        Tracked {
            inner,
            bytes,
            lines,
        }
    }
}

impl<R: BufRead> Read for Tracked<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let available = self.fill_buf()?;
        let n = available.len().min(buf.len());
        buf[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl<R: BufRead> BufRead for Tracked<'_, R> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        self.inner.fill_buf()
    }

    fn consume(&mut self, n: usize) {
        if n > 0 {
            // The bytes consumed are the start of the buffer just filled (asking for it
            // again reads nothing).
            if let Ok(buf) = self.inner.fill_buf() {
                let taken = &buf[..n.min(buf.len())];
                let feeds = memchr_iter(b'\n', taken).count() as u64;
                self.lines.set(self.lines.get() + feeds);
            }
            self.bytes.set(self.bytes.get() + n as u64);
        }
        self.inner.consume(n);
    }
}

/// Reads the next block: `BLOCK_BYTES`, then to the end of its last line, but at most
/// `PLAIN_LINE_BYTES` further (a block cut inside a long line is not plain). Empty at
/// the end of the input.
pub(crate) fn read_block(input: &mut impl BufRead, block: &mut Vec<u8>) -> io::Result<()> {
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
    let limit = block.len() + PLAIN_LINE_BYTES;
    while block.last() != Some(&b'\n') && block.len() < limit {
        let available = input.fill_buf()?;
        if available.is_empty() {
            break;
        }
        let room = &available[..available.len().min(limit - block.len())];
        let take = memchr(b'\n', room).map_or(room.len(), |i| i + 1);
        block.extend_from_slice(&room[..take]);
        input.consume(take);
    }
    Ok(())
}

/// The line feeds in `block` if it can be read without the CSV reader: UTF-8, no
/// quote, a carriage return only before a line feed, every line shorter than
/// `PLAIN_LINE_BYTES`. `None` if not.
pub(crate) fn plain_lines(block: &[u8]) -> Option<u64> {
    if std::str::from_utf8(block).is_err() {
        return None;
    }
    plain_line_feeds(block)
}

/// `plain_lines` of a block known to be UTF-8.
pub(crate) fn plain_line_feeds(block: &[u8]) -> Option<u64> {
    if memchr(b'"', block).is_some() {
        return None;
    }
    if memchr_iter(b'\r', block).any(|i| block.get(i + 1) != Some(&b'\n')) {
        return None;
    }
    let (mut start, mut feeds) = (0, 0);
    for i in memchr_iter(b'\n', block) {
        if i - start >= PLAIN_LINE_BYTES {
            return None;
        }
        start = i + 1;
        feeds += 1;
    }
    (block.len() - start < PLAIN_LINE_BYTES).then_some(feeds)
}

/// An evaluated row's output values (`OUTPUT_COLUMNS` but the last two, and
/// flight_idle), or its error message.
type Outcome = Result<([f64; 7], bool), String>;

/// The states of one run of rows of one aircraft and their outcomes.
struct Run<'s> {
    states: &'s [FlightState],
    outcomes: &'s mut [Outcome],
}

impl BatchRows for Run<'_> {
    type Error = ModelError;
    #[inline]
    fn read_state(&mut self, row: usize, state: &mut FlightState) -> Result<(), ModelError> {
        *state = self.states[row];
        Ok(())
    }
    fn failed(&mut self, row: usize, error: ModelError) {
        self.outcomes[row] = Err(error.to_string());
    }
    #[inline]
    fn evaluated(&mut self, chunk: &Chunk) {
        let p = &chunk.points;
        for k in 0..chunk.len {
            if chunk.ok[k] {
                self.outcomes[chunk.start + k] = Ok((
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

/// One row of a block: its line, its fields (a range of `Scratch::fields`), and the
/// index of its state or why it has none.
struct Row {
    line: (usize, usize),
    fields: std::ops::Range<usize>,
    /// Whether the fields are the line as it is (nothing trimmed, the header's width).
    verbatim: bool,
    state: Result<usize, String>,
}

/// The work space of one thread, kept from block to block (no allocation per row).
#[derive(Default)]
struct Scratch<'a> {
    /// Byte ranges of the trimmed fields of the block, row after row.
    fields: Vec<(usize, usize)>,
    rows: Vec<Row>,
    states: Vec<FlightState>,
    /// The first state of each run of states of one aircraft, and the aircraft.
    runs: Vec<(usize, &'a Aircraft)>,
    outcomes: Vec<Outcome>,
}

/// Evaluates the plain lines of `block` into `out`: the rows as `process_records`
/// writes them.
fn evaluate_block<'a>(
    table: &Table<'a>,
    block: &[u8],
    out: &mut Vec<u8>,
    scratch: &mut Scratch<'a>,
) -> Counts {
    out.clear();
    // `plain_lines` checked the block is UTF-8.
    let text = std::str::from_utf8(block).unwrap_or("");
    let bytes = text.as_bytes();
    let Scratch {
        fields,
        rows,
        states,
        runs,
        outcomes,
    } = scratch;
    fields.clear();
    rows.clear();
    states.clear();
    runs.clear();
    let width = table.width;
    let mut last: Option<(&str, &'a Aircraft)> = None;
    let (mut line_start, mut field_start) = (0, 0);
    // One pass over the commas and line feeds (the block's end ends a line too).
    let stops = separators(bytes);
    for at in stops {
        if bytes.get(at) == Some(&b',') {
            fields.push(trimmed(bytes, field_start, at));
            field_start = at + 1;
            continue;
        }
        let start = line_start;
        // `plain_lines` checked a carriage return is only before a line feed.
        let end = if at > start && bytes[at - 1] == b'\r' {
            at - 1
        } else {
            at
        };
        let first = rows.last().map_or(0, |r| r.fields.end);
        if start == end {
            // The CSV reader skips blank lines (which hold no comma).
            (line_start, field_start) = (at + 1, at + 1);
            continue;
        }
        fields.push(trimmed(bytes, field_start, end));
        (line_start, field_start) = (at + 1, at + 1);
        let row = &fields[first..];
        let kept: usize = row.iter().map(|&(a, b)| b - a).sum();
        let verbatim = row.len() == width && kept + width - 1 == end - start;
        let state = if row.len() != width {
            Err(format!("row has {} fields, header has {width}", row.len()))
        } else {
            table
                .columns
                .state_of(|i| row.get(i).map(|&(a, b)| &text[a..b]))
                .and_then(|(code, state)| {
                    let aircraft = match last {
                        Some((c, a)) if c == code => a,
                        _ => {
                            let a = table.db.get(code).map_err(|e| e.to_string())?;
                            last = Some((code, a));
                            a
                        }
                    };
                    if runs.last().is_none_or(|&(_, r)| !std::ptr::eq(r, aircraft)) {
                        runs.push((states.len(), aircraft));
                    }
                    states.push(state);
                    Ok(states.len() - 1)
                })
        };
        rows.push(Row {
            line: (start, end),
            fields: first..fields.len(),
            verbatim,
            state,
        });
    }
    // The runs through the batch kernel: the numbers and messages of `evaluate`, bit
    // for bit.
    // The kernel gives every row of a run its outcome (`evaluated` or `failed`), so the
    // previous block's outcomes are overwritten, not cleared first.
    if outcomes.len() < states.len() {
        outcomes.resize(states.len(), Ok(([0.0; 7], false)));
    }
    for (r, &(first, aircraft)) in runs.iter().enumerate() {
        let end = runs.get(r + 1).map_or(states.len(), |next| next.0);
        let mut run = Run {
            states: &states[first..end],
            outcomes: &mut outcomes[first..end],
        };
        // The options were checked when read, so the call itself does not fail; if it
        // did, its rows would say why.
        if let Err(e) = evaluate_rows(aircraft, table.options, end - first, &mut run) {
            run.outcomes.fill(Err(e.to_string()));
        }
    }
    let mut counts = Counts::default();
    let mut line = LineBuffer::default();
    for row in rows.iter() {
        counts.rows += 1;
        if row.verbatim {
            line.push_bytes(out, &bytes[row.line.0..row.line.1]);
        } else {
            line.flush(out);
            // Trimmed, padded or cut to the header's width.
            let row_fields = &fields[row.fields.clone()];
            for k in 0..width {
                if k > 0 {
                    out.push(b',');
                }
                if let Some(&(a, b)) = row_fields.get(k) {
                    out.extend_from_slice(&bytes[a..b]);
                }
            }
        }
        let outcome = match &row.state {
            Ok(i) => outcomes[*i].as_ref().map_err(String::as_str),
            Err(message) => Err(message.as_str()),
        };
        match outcome {
            Ok((values, flight_idle)) => {
                counts.ok += 1;
                for &x in values {
                    line.push(out, b',');
                    if x.is_finite() {
                        // The text of `csv_number` (`{}`).
                        line.push_f64(out, x);
                    }
                }
                line.push_bytes(
                    out,
                    if *flight_idle {
                        b",true,ok\n"
                    } else {
                        b",false,ok\n"
                    },
                );
                line.flush(out);
            }
            Err(message) => {
                line.flush(out);
                out.extend(std::iter::repeat_n(b',', OUTPUT_COLUMNS.len()));
                write_csv_field(out, message.as_bytes());
                out.push(b'\n');
            }
        }
    }
    counts
}

/// The positions of the commas and line feeds in `bytes`, in order, then `bytes.len()`
/// (the end of the last line): found 64 bytes at a time as a bit mask, faster than a
/// search per separator when they are a few bytes apart.
pub(crate) fn separators(bytes: &[u8]) -> Separators<'_> {
    Separators {
        bytes,
        base: 0,
        next_chunk: 0,
        mask: 0,
        ended: false,
    }
}

/// The iterator of `separators`: a plain loop over the chunks' masks (an adapter chain
/// of `flat_map` and `chain` cost about 40 instructions per separator).
pub(crate) struct Separators<'b> {
    bytes: &'b [u8],
    /// Where the chunk of `mask` starts, and the next chunk.
    base: usize,
    next_chunk: usize,
    /// The separators of the chunk not yet returned.
    mask: u64,
    ended: bool,
}

impl Iterator for Separators<'_> {
    type Item = usize;

    #[inline]
    fn next(&mut self) -> Option<usize> {
        while self.mask == 0 {
            let start = self.next_chunk;
            let Some(rest) = self.bytes.get(start..).filter(|r| !r.is_empty()) else {
                if self.ended {
                    return None;
                }
                self.ended = true;
                return Some(self.bytes.len());
            };
            self.base = start;
            self.next_chunk = start + 64;
            self.mask = match rest.first_chunk::<64>() {
                Some(full) => separator_mask(full),
                None => {
                    // The last, short chunk, padded with zeros (no separator).
                    let mut padded = [0u8; 64];
                    padded[..rest.len()].copy_from_slice(rest);
                    separator_mask(&padded)
                }
            };
        }
        let j = self.mask.trailing_zeros() as usize;
        self.mask &= self.mask - 1;
        Some(self.base + j)
    }
}

/// Bit j set where `chunk[j]` is a comma or a line feed: eight bytes at a time in a
/// 64-bit word (portable code of about two instructions per byte).
#[inline]
fn separator_mask(chunk: &[u8; 64]) -> u64 {
    let equal = bytes_equal;
    let mut mask = 0u64;
    for (w, word) in chunk.chunks_exact(8).enumerate() {
        let word = u64::from_le_bytes(word.try_into().unwrap_or([0; 8]));
        let flags = equal(word, b',') | equal(word, b'\n');
        // Gathers the eight high bits (at 7, 15, …, 63) into the top byte: byte i's bit
        // moves to 56 + i, and no two partial products meet, so nothing carries.
        let packed = (flags >> 7).wrapping_mul(0x0102_0408_1020_4080) >> 56;
        mask |= packed << (8 * w);
    }
    mask
}

/// The range `start..end` of `bytes` without ASCII white space at either end (as the
/// CSV reader trims fields).
#[inline]
fn trimmed(bytes: &[u8], mut start: usize, mut end: usize) -> (usize, usize) {
    while start < end && bytes[start].is_ascii_whitespace() {
        start += 1;
    }
    while end > start && bytes[end - 1].is_ascii_whitespace() {
        end -= 1;
    }
    (start, end)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separators_are_every_comma_and_line_feed_in_order_then_the_end() {
        // Every byte value at every position of a chunk, and lengths around 64.
        let mut next = crate::number::tests::bits(0x2545_f491_4f6c_dd1d);
        for len in (0..200).chain([511, 512, 513, 4096]) {
            for round in 0..20 {
                let bytes: Vec<u8> = (0..len)
                    .map(|_| match (next() % 4, round % 2) {
                        (0, _) => b',',
                        (1, 0) => b'\n',
                        _ => next() as u8,
                    })
                    .collect();
                let expected: Vec<usize> = (0..len)
                    .filter(|&i| bytes[i] == b',' || bytes[i] == b'\n')
                    .chain([len])
                    .collect();
                assert_eq!(separators(&bytes).collect::<Vec<_>>(), expected, "{len}");
            }
        }
    }
}
