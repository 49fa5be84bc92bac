//! The fleet's input: files read in blocks of plain lines, each block parsed into
//! samples (on a worker when there are several threads), the rows put together into
//! flights in input order on the calling thread (`FlightAssembler`), and each finished
//! flight handed on to run. The order of the blocks, and so of the rows and flights, is
//! the input's whatever thread parsed them: the same flights in the same order for any
//! number of threads.

use super::Args;
use crate::table_input::{split_plain_lines, Cells, Next, Table};
use psmodel::decimal::parse_cell_or_nan;
use psmodel::fleet::assemble::DEFAULT_MAX_ROWS_BEHIND;
use psmodel::fleet::{AssembledFlight, FlightAssembler, FlightInput, FlightResult};
use psmodel::trajectory::{ColumnMap, Sample};
use std::sync::Arc;

/// Rows read through the CSV reader (a file or the rest of a file whose lines are not
/// plain) or from Parquet, gathered at a time.
const ROWS_PER_BATCH: usize = 4096;

/// Where the identifying columns of a file are.
pub(super) struct IdColumns {
    key: Vec<usize>,
    flight_id: Option<usize>,
    icao24: Option<usize>,
    callsign: Option<usize>,
    typecode: Option<usize>,
    mass: Option<usize>,
    longitude: Option<usize>,
}

fn find(header: &[String], name: &str) -> Option<usize> {
    header.iter().position(|h| h == name)
}

impl IdColumns {
    fn from_header(header: &[String], args: &Args) -> Result<IdColumns, String> {
        let key = if !args.flight_id.is_empty() {
            args.flight_id
                .iter()
                .map(|c| {
                    find(header, c).ok_or_else(|| {
                        format!(
                            "--flight-id: no column '{c}' (columns: {})",
                            header.join(", ")
                        )
                    })
                })
                .collect::<Result<Vec<_>, _>>()?
        } else if let Some(i) = find(header, "flight_id") {
            vec![i]
        } else {
            match (find(header, "icao24"), find(header, "callsign")) {
                (Some(a), Some(c)) => vec![a, c],
                (Some(a), None) => vec![a],
                _ => {
                    return Err(format!(
                        "no flight id column (flight_id, or icao24 and callsign): give \
                         --flight-id (columns: {})",
                        header.join(", ")
                    ))
                }
            }
        };
        let typecode = find(header, &args.aircraft_column);
        if typecode.is_none() && args.aircraft.is_none() {
            return Err(format!(
                "no type column '{}': give --aircraft-column or --aircraft",
                args.aircraft_column
            ));
        }
        let mass = match &args.mass_column {
            Some(c) => {
                Some(find(header, c).ok_or_else(|| format!("--mass-column: no column '{c}'"))?)
            }
            None => None,
        };
        Ok(IdColumns {
            key,
            flight_id: find(header, "flight_id"),
            icao24: find(header, "icao24"),
            callsign: find(header, "callsign"),
            typecode,
            mass,
            longitude: find(header, "longitude_deg").or_else(|| find(header, "longitude")),
        })
    }
}

/// The columns of one file: the trajectory's and the fleet's own.
pub(super) struct Layout {
    map: ColumnMap,
    ids: IdColumns,
}

/// One row as parsed: its sample and the fleet's own cells; its key and identifiers
/// are byte ranges of `Parsed::block` (the key of several columns, of `Parsed::keys`).
struct ParsedRow {
    sample: Sample,
    longitude_deg: f64,
    mass_kg: f64,
    key: (usize, usize),
    /// flight_id, icao24, callsign and type designator, trimmed.
    ids: [(usize, usize); 4],
}

/// The rows of a block (or of a batch read by the CSV reader), parsed, in input order,
/// with the block's text (kept for the next block read into it).
#[derive(Default)]
pub(super) struct Parsed {
    /// The block of plain lines; for rows read by the CSV reader, the identifiers
    /// copied out of their rows.
    pub block: String,
    /// The keys of several columns, one after the other.
    keys: String,
    /// Whether the keys are in `keys` rather than `block`.
    joined_keys: bool,
    rows: Vec<ParsedRow>,
}

/// A thread's space for splitting blocks, kept from block to block.
#[derive(Default)]
pub(super) struct Split {
    fields: Vec<(usize, usize)>,
    rows: Vec<(usize, usize)>,
}

/// The byte range of `part` (a slice of `whole`, or empty) in `whole`.
#[inline]
fn range_in(whole: &str, part: &str) -> (usize, usize) {
    if part.is_empty() {
        return (0, 0);
    }
    let start = (part.as_ptr() as usize).wrapping_sub(whole.as_ptr() as usize);
    debug_assert!(start + part.len() <= whole.len());
    (start, start + part.len())
}

impl Parsed {
    fn clear(&mut self) {
        self.keys.clear();
        self.rows.clear();
    }

    /// Parses the plain lines of `self.block` (read by `Table::next_block`).
    pub fn parse_block(&mut self, layout: &Layout, split: &mut Split) {
        self.clear();
        split_plain_lines(self.block.as_bytes(), &mut split.fields, &mut split.rows);
        let block = std::mem::take(&mut self.block);
        for &(a, b) in &split.rows {
            let cells = Cells::new(&block, &split.fields[a..b]);
            self.push(layout, cells, |text| range_in(&block, text));
        }
        self.block = block;
    }

    /// Parses a row read by the CSV reader (its identifiers copied into `block`).
    fn push_copied(&mut self, layout: &Layout, cells: Cells<'_>) {
        let mut block = std::mem::take(&mut self.block);
        self.push(layout, cells, |text| {
            let start = block.len();
            block.push_str(text);
            (start, block.len())
        });
        self.block = block;
    }

    /// Parses one row; `place` gives an identifier's range in `self.block`.
    #[inline]
    fn push(
        &mut self,
        layout: &Layout,
        cells: Cells<'_>,
        place: impl FnMut(&str) -> (usize, usize),
    ) {
        self.joined_keys = layout.ids.key.len() > 1;
        let row = parse_row(layout, cells, &mut self.keys, place);
        self.rows.push(row);
    }
}

/// Parses one row: a key of several columns is written into `keys`; `place` gives an
/// identifier's range in the block.
#[inline]
fn parse_row(
    layout: &Layout,
    cells: Cells<'_>,
    keys: &mut String,
    mut place: impl FnMut(&str) -> (usize, usize),
) -> ParsedRow {
    let ids = &layout.ids;
    let cell = |column: Option<usize>| column.and_then(|i| cells.get(i)).map_or("", trimmed);
    let key = if let [only] = ids.key[..] {
        place(cell(Some(only)))
    } else {
        let start = keys.len();
        for (n, &i) in ids.key.iter().enumerate() {
            if n > 0 {
                keys.push('\u{1f}');
            }
            keys.push_str(cell(Some(i)));
        }
        (start, keys.len())
    };
    let ids_at = [
        place(cell(ids.flight_id)),
        place(cell(ids.icao24)),
        place(cell(ids.callsign)),
        place(cell(ids.typecode)),
    ];
    let num = |c: Option<usize>| {
        c.and_then(|i| cells.get(i))
            .map_or(f64::NAN, parse_cell_or_nan)
    };
    ParsedRow {
        sample: layout.map.parse_row(|i| cells.get(i)),
        longitude_deg: num(ids.longitude),
        mass_kg: if ids.mass.is_some() {
            num(ids.mass)
        } else {
            f64::NAN
        },
        key,
        ids: ids_at,
    }
}

/// The rows of a flight as they are read, in the form the flight runs from (handed
/// over without a copy), with the first non-empty identifiers and mass seen.
#[derive(Default)]
pub(super) struct Gathered {
    samples: Vec<Sample>,
    longitude_deg: Vec<f64>,
    mass_kg: Option<f64>,
    /// The first non-empty flight_id, icao24, callsign and type designator.
    ids: [String; 4],
}

/// The emptied vectors of a flight that has run, for a new flight.
pub(super) struct Spare {
    samples: Vec<Sample>,
    longitude_deg: Vec<f64>,
}

/// A flight ready to run, with what the flights table repeats of its input.
pub(super) struct Job {
    pub seq: u64,
    flight_id: String,
    icao24: String,
    callsign: String,
    pub input: FlightInput,
}

/// A record's outcomes (one per flight in it), with their identification.
pub(super) struct Done {
    pub job_ids: [String; 4],
    pub results: Vec<FlightResult>,
}

impl Job {
    /// The outcome of the job, and its vectors emptied for a new flight.
    pub fn done(self, results: Vec<FlightResult>) -> (Done, Spare) {
        let FlightInput {
            designator,
            mut samples,
            mut longitude_deg,
            ..
        } = self.input;
        samples.clear();
        longitude_deg.clear();
        let done = Done {
            job_ids: [self.flight_id, self.icao24, self.callsign, designator],
            results,
        };
        (
            done,
            Spare {
                samples,
                longitude_deg,
            },
        )
    }
}

/// Where `read_all` has its blocks parsed and its flights run: on the calling thread,
/// or on a pool of workers.
pub(super) trait Exec {
    /// Whether blocks are parsed on the calling thread (then `read_all` parses each
    /// row straight into its flight, and `parse` is not used).
    fn inline(&self) -> bool;
    /// Parses the block in `parsed.block`, now or on a worker. The parsed blocks come
    /// back from `next_parsed` in the order they were given.
    fn parse(&mut self, layout: &Arc<Layout>, parsed: Parsed) -> Result<(), String>;
    /// Blocks given to `parse` and not yet taken back.
    fn parsing(&self) -> usize;
    /// Blocks that may be parsing at once.
    fn capacity(&self) -> usize;
    /// The oldest block parsed (waiting for it).
    fn next_parsed(&mut self) -> Result<Parsed, String>;
    /// Runs a finished flight, now or on a worker.
    fn run(&mut self, job: Job) -> Result<(), String>;
    /// The emptied vectors of a flight that has run, if any.
    fn spare(&mut self) -> Option<Spare>;
}

/// Reads every file, assembles the flights and runs each finished one through `exec`.
/// Per row on the calling thread: one hash look-up of the flight's key, the sample
/// moved into its flight's vector, the identifiers copied only while the flight has
/// none (no allocation once the vectors of the flights in progress have grown).
pub(super) fn read_all(args: &Args, exec: &mut impl Exec) -> Result<(), String> {
    let mut reading = Reading {
        assembler: FlightAssembler::new(args.silence_s, DEFAULT_MAX_ROWS_BEHIND),
        finished: Vec::new(),
        seq: 0,
        default_type: args.aircraft.as_deref().unwrap_or(""),
        free: Vec::new(),
        split: Split::default(),
    };
    for path in &args.inputs {
        let name = path.display();
        let (mut table, header) = Table::open(path)?;
        let refs: Vec<&str> = header.iter().map(String::as_str).collect();
        let map = ColumnMap::from_header(&refs).map_err(|e| format!("{name}: {e}"))?;
        let ids = IdColumns::from_header(&header, args).map_err(|e| format!("{name}: {e}"))?;
        let layout = Arc::new(Layout { map, ids });
        loop {
            while exec.parsing() >= exec.capacity() {
                let parsed = exec.next_parsed()?;
                reading.gather(parsed, &layout, exec)?;
            }
            let mut parsed = reading.free.pop().unwrap_or_default();
            match table.next_block(&mut parsed.block)? {
                Next::Plain if exec.inline() => reading.parse_and_gather(parsed, &layout, exec)?,
                Next::Plain => exec.parse(&layout, parsed)?,
                Next::End => {
                    reading.free.push(parsed);
                    break;
                }
                Next::Rows => {
                    // The rest of the file row by row, after the blocks before it.
                    while exec.parsing() > 0 {
                        let parsed = exec.next_parsed()?;
                        reading.gather(parsed, &layout, exec)?;
                    }
                    let mut more = true;
                    while more {
                        parsed = reading.free.pop().unwrap_or(parsed);
                        parsed.clear();
                        parsed.block.clear();
                        while more && parsed.rows.len() < ROWS_PER_BATCH {
                            more = table
                                .next_row(|cells| parsed.push_copied(&layout, cells))
                                .map_err(|e| format!("{name}: {e}"))?;
                        }
                        reading.gather(std::mem::take(&mut parsed), &layout, exec)?;
                    }
                    break;
                }
            }
        }
        while exec.parsing() > 0 {
            let parsed = exec.next_parsed()?;
            reading.gather(parsed, &layout, exec)?;
        }
    }
    let assembler = std::mem::replace(&mut reading.assembler, FlightAssembler::new(1.0, 1));
    reading.finished.extend(assembler.finish());
    reading.send(exec)
}

/// The state of `read_all`.
struct Reading<'a> {
    assembler: FlightAssembler<Gathered>,
    finished: Vec<AssembledFlight<Gathered>>,
    /// The next flight's place in the output.
    seq: u64,
    default_type: &'a str,
    /// Parsed blocks to reuse.
    free: Vec<Parsed>,
    /// For `parse_and_gather`.
    split: Split,
}

impl Reading<'_> {
    /// Puts the parsed rows into their flights and runs the flights they finish (and
    /// keeps `parsed` for reuse).
    fn gather(
        &mut self,
        parsed: Parsed,
        layout: &Layout,
        exec: &mut impl Exec,
    ) -> Result<(), String> {
        let has_mass = layout.ids.mass.is_some();
        let text = parsed.block.as_str();
        let keys = if parsed.joined_keys {
            parsed.keys.as_str()
        } else {
            text
        };
        for row in &parsed.rows {
            self.gather_row(row, text, keys, has_mass, exec);
        }
        self.free.push(parsed);
        self.send(exec)
    }

    /// Parses the block of `parsed` and puts each row into its flight at once (one
    /// thread: the row goes from the text to its flight without a stop in between),
    /// then runs the flights it finishes (and keeps `parsed` for reuse).
    fn parse_and_gather(
        &mut self,
        mut parsed: Parsed,
        layout: &Layout,
        exec: &mut impl Exec,
    ) -> Result<(), String> {
        let has_mass = layout.ids.mass.is_some();
        let joined = layout.ids.key.len() > 1;
        let split = &mut self.split;
        split_plain_lines(parsed.block.as_bytes(), &mut split.fields, &mut split.rows);
        let block = parsed.block.as_str();
        for &(a, b) in &self.split.rows {
            let cells = Cells::new(block, &self.split.fields[a..b]);
            parsed.keys.clear();
            let row = parse_row(layout, cells, &mut parsed.keys, |t| range_in(block, t));
            let keys = if joined { parsed.keys.as_str() } else { block };
            let key = &keys[row.key.0..row.key.1];
            Self::gather_into(
                &mut self.assembler,
                &mut self.finished,
                key,
                &row,
                block,
                has_mass,
                exec,
            );
        }
        self.free.push(parsed);
        self.send(exec)
    }

    /// Puts one parsed row into its flight.
    #[inline]
    fn gather_row(
        &mut self,
        row: &ParsedRow,
        text: &str,
        keys: &str,
        has_mass: bool,
        exec: &mut impl Exec,
    ) {
        let key = &keys[row.key.0..row.key.1];
        Self::gather_into(
            &mut self.assembler,
            &mut self.finished,
            key,
            row,
            text,
            has_mass,
            exec,
        );
    }

    #[inline]
    fn gather_into(
        assembler: &mut FlightAssembler<Gathered>,
        finished: &mut Vec<AssembledFlight<Gathered>>,
        key: &str,
        row: &ParsedRow,
        text: &str,
        has_mass: bool,
        exec: &mut impl Exec,
    ) {
        let add = |g: &mut Gathered| {
            if g.samples.capacity() == 0 {
                if let Some(s) = exec.spare() {
                    (g.samples, g.longitude_deg) = (s.samples, s.longitude_deg);
                }
            }
            g.samples.push(row.sample);
            g.longitude_deg.push(row.longitude_deg);
            if has_mass && g.mass_kg.is_none() {
                g.mass_kg = Some(row.mass_kg).filter(|m| m.is_finite());
            }
            for (kept, &(a, b)) in g.ids.iter_mut().zip(&row.ids) {
                if kept.is_empty() {
                    kept.push_str(&text[a..b]);
                }
            }
        };
        assembler.push(key, row.sample.time_s, add, finished);
    }

    /// Runs the finished flights.
    fn send(&mut self, exec: &mut impl Exec) -> Result<(), String> {
        for f in self.finished.drain(..) {
            exec.run(job(self.seq, &f.key, f.rows, self.default_type))?;
            self.seq += 1;
        }
        Ok(())
    }
}

/// `text.trim()`, without the look at each end's character when both end bytes are
/// ASCII other than white space (the usual identifier).
#[inline]
fn trimmed(text: &str) -> &str {
    let plain = |b: &u8| (b'!'..=b'~').contains(b);
    let bytes = text.as_bytes();
    if bytes.first().is_some_and(plain) && bytes.last().is_some_and(plain) {
        text
    } else {
        text.trim()
    }
}

/// A flight's rows as a job; without a flight_id column the flight's id is its key
/// (`icao24-callsign`), without a type the `--aircraft` one.
fn job(seq: u64, key: &str, rows: Gathered, default_type: &str) -> Job {
    let [flight_id, icao24, callsign, designator] = rows.ids;
    let flight_id = match flight_id {
        given if !given.is_empty() => given,
        _ => key.replace('\u{1f}', "-"),
    };
    Job {
        seq,
        flight_id,
        icao24,
        callsign,
        input: FlightInput {
            designator: if designator.is_empty() {
                default_type.to_string()
            } else {
                designator
            },
            mass_kg: rows.mass_kg,
            longitude_deg: rows.longitude_deg,
            samples: rows.samples,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::trimmed;

    #[test]
    fn trimmed_is_str_trim() {
        for text in [
            "",
            " ",
            "a",
            "3c6444",
            " DLH4AB",
            "DLH4AB ",
            "\tA320\n",
            "\u{a0}A320",
            "A320\u{2003}",
            "\u{b}x",
            "x\u{c}",
            "\u{7f}x",
            "~!",
            "é",
            " é ",
            "a b",
        ] {
            assert_eq!(trimmed(text), text.trim(), "{text:?}");
        }
    }
}
