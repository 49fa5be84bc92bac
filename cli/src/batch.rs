//! `psmodel batch`: one output row per input row, in order, each with its status.
//!
//! The file is streamed: memory does not grow with its length. A row that cannot be
//! evaluated keeps its input columns, gets empty numeric fields and the reason in
//! `status`.

use super::common::{csv_number, DatabaseArgs, OptionArgs};
use psmodel::decimal::parse_plain_decimal;

// The path is spelled out so that the fuzz target that compiles this file in (by a
// `#[path]`, which makes it a directory's module file) finds it too.
#[path = "batch/fast.rs"]
pub(crate) mod fast;
use psmodel::csv_rows::{cell_number, CsvRows, RowError, RowSpan};
use psmodel::{evaluate, AirTemperature, AircraftDatabase, FlightState, ModelOptions, PointResult};
use std::io::{BufRead, Read, Write};
use std::path::PathBuf;

/// Arguments of `psmodel batch`.
#[derive(clap::Args)]
pub struct Args {
    /// Input CSV with columns aircraft, mass_kg, mach, flight_level and optional
    /// air_temperature_k (empty: ISA), rate_of_climb_m_s, tas_rate_m_s2 (empty: 0),
    /// latitude_deg (empty: constant ISA g). '-' reads standard input.
    pub input: PathBuf,
    /// Output CSV (default: standard output).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Threads for a large input (default: one per core). The output is the same for
    /// any number.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub options: OptionArgs,
    #[command(flatten)]
    pub database: DatabaseArgs,
}

/// Output columns appended after the input columns.
pub const OUTPUT_COLUMNS: [&str; 9] = [
    "lift_coefficient",
    "drag_coefficient",
    "lift_to_drag",
    "thrust_n",
    "thrust_coefficient",
    "overall_efficiency_in_service",
    "fuel_flow_kg_s",
    "flight_idle",
    "status",
];

const REQUIRED: [&str; 4] = ["aircraft", "mass_kg", "mach", "flight_level"];

pub fn run(args: &Args) -> Result<(), String> {
    let db = args.database.load()?;
    let options = args.options.options()?;
    let input: Box<dyn Read> = if args.input.as_os_str() == "-" {
        Box::new(std::io::stdin())
    } else {
        Box::new(
            std::fs::File::open(&args.input)
                .map_err(|e| format!("{}: {e}", args.input.display()))?,
        )
    };
    let output: Box<dyn Write> = match &args.output {
        Some(p) => Box::new(std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?),
        None => Box::new(std::io::stdout().lock()),
    };
    let threads = match args.threads {
        Some(0) => return Err("--threads = 0 is invalid (allowed: 1 or more)".into()),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let counts = process(&db, &options, threads, input, output)?;
    eprintln!(
        "psmodel batch: {} rows, {} ok, {} with errors",
        counts.0,
        counts.1,
        counts.0 - counts.1
    );
    Ok(())
}

/// Streams `input` to `output` on up to `threads` threads; returns (rows, rows ok).
///
/// Plain lines (no quote, no lone carriage return, UTF-8, short) are read in blocks
/// without the CSV reader, evaluated through the batch kernel and written with a
/// shortest-digits formatter, blocks on several threads; a block that is not plain
/// goes through the CSV reader and writer (positions in its messages counted from the
/// start). The output is the bytes of `process_records` either way (tested).
pub fn process(
    db: &AircraftDatabase,
    options: &ModelOptions,
    threads: usize,
    input: impl Read,
    output: impl Write,
) -> Result<(usize, usize), String> {
    fast::process(db, options, threads, input, output)
}

/// `process` with the CSV reader and writer for every row: the reference the fast path
/// is tested against.
#[cfg(test)]
pub fn process_records(
    db: &AircraftDatabase,
    options: &ModelOptions,
    input: impl Read,
    output: impl Write,
) -> Result<(usize, usize), String> {
    // Bounded rows: a huge or stray-quoted row is a row error or a warning, never an
    // abort or memory grown to the longest row.
    let mut reader = CsvRows::new(std::io::BufReader::new(input)).trim(true);
    let table = Table::read_header(db, options, &mut reader)?;
    let mut writer = csv::WriterBuilder::new().flexible(true).from_writer(output);
    table.write_header(&mut writer)?;
    let mut counts = Counts::default();
    table.record_rows(&mut reader, &mut writer, &mut counts, 0, || false)?;
    writer.flush().map_err(|e| e.to_string())?;
    Ok((counts.rows, counts.ok))
}

/// Rows read and rows evaluated so far.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
struct Counts {
    rows: usize,
    ok: usize,
}

impl Counts {
    fn add(&mut self, other: Counts) {
        self.rows += other.rows;
        self.ok += other.ok;
    }
}

/// What turns an input row into its output row: the model, the input's columns.
struct Table<'a> {
    db: &'a AircraftDatabase,
    options: &'a ModelOptions,
    headers: csv::StringRecord,
    columns: Columns,
    width: usize,
}

impl<'a> Table<'a> {
    /// Reads the header row (the input's first row).
    fn read_header<R: BufRead>(
        db: &'a AircraftDatabase,
        options: &'a ModelOptions,
        reader: &mut CsvRows<R>,
    ) -> Result<Table<'a>, String> {
        let mut headers = csv::StringRecord::new();
        match reader.next_text_row(&mut headers).map_err(read_error)? {
            None => {
                return Err(format!(
                    "the input is empty: it has no header row (the first row names the \
                     columns; required: {})",
                    REQUIRED.join(", ")
                ))
            }
            Some(Err(e)) => return Err(format!("input header: {e}")),
            Some(Ok(_)) => {}
        }
        let columns = Columns::of(&headers)?;
        let width = headers.len();
        Ok(Table {
            db,
            options,
            headers,
            columns,
            width,
        })
    }

    fn write_header<W: Write>(&self, writer: &mut csv::Writer<W>) -> Result<(), String> {
        let mut out_header: Vec<&str> = self.headers.iter().collect();
        out_header.extend(OUTPUT_COLUMNS);
        writer.write_record(&out_header).map_err(|e| e.to_string())
    }

    /// Rows through the CSV reader and writer, to the end of the input or until `stop()`
    /// (asked after each row). `line_shift` is added to the lines the reader counts
    /// (it may have started after the input's start).
    fn record_rows<R: BufRead, W: Write>(
        &self,
        reader: &mut CsvRows<R>,
        writer: &mut csv::Writer<W>,
        counts: &mut Counts,
        line_shift: i64,
        mut stop: impl FnMut() -> bool,
    ) -> Result<(), String> {
        let width = self.width;
        let mut record = csv::StringRecord::new();
        while let Some(read) = reader.next_text_row(&mut record).map_err(read_error)? {
            counts.rows += 1;
            let read = read
                .map(|span| shifted(span, line_shift))
                .map_err(|e| shifted_error(e, line_shift));
            if let Some(warning) = read.as_ref().ok().and_then(|span| span.quote_warning()) {
                eprintln!("psmodel batch: warning: row {}: {warning}", counts.rows);
            }
            let record = read.map(|_| &record);
            let (fields, outcome): (Vec<String>, Result<PointResult, String>) = match record {
                Ok(r) => {
                    let mut fields: Vec<String> = r.iter().map(str::to_string).collect();
                    let outcome = if fields.len() != width {
                        Err(format!(
                            "row has {} fields, header has {width}",
                            fields.len()
                        ))
                    } else {
                        self.columns.state(r).and_then(|(code, state)| {
                            let ac = self.db.get(&code).map_err(|e| e.to_string())?;
                            evaluate(ac, &state, self.options).map_err(|e| e.to_string())
                        })
                    };
                    fields.resize(width, String::new());
                    (fields, outcome)
                }
                Err(e) => (vec![String::new(); width], Err(e.to_string())),
            };
            let mut out = fields;
            match outcome {
                Ok(p) => {
                    counts.ok += 1;
                    out.extend([
                        csv_number(p.lift_coefficient),
                        csv_number(p.drag_coefficient),
                        csv_number(p.lift_to_drag),
                        csv_number(p.thrust_n),
                        csv_number(p.thrust_coefficient),
                        csv_number(p.overall_efficiency_in_service),
                        csv_number(p.fuel_flow_kg_s),
                        p.flight_idle.to_string(),
                        "ok".to_string(),
                    ]);
                }
                Err(message) => {
                    out.extend(std::iter::repeat_n(String::new(), OUTPUT_COLUMNS.len() - 1));
                    out.push(message);
                }
            }
            writer.write_record(&out).map_err(|e| e.to_string())?;
            if stop() {
                break;
            }
        }
        Ok(())
    }
}

fn read_error(e: std::io::Error) -> String {
    format!("reading the input: {e}")
}

/// `span` with `shift` added to its lines.
fn shifted(span: RowSpan, shift: i64) -> RowSpan {
    let line = |l: u64| l.saturating_add_signed(shift);
    RowSpan {
        first_line: line(span.first_line),
        last_line: line(span.last_line),
        bytes: span.bytes,
    }
}

/// `error` with `shift` added to the lines of its span.
fn shifted_error(error: RowError, shift: i64) -> RowError {
    match error {
        RowError::TooLong { span } => RowError::TooLong {
            span: shifted(span, shift),
        },
        RowError::TooManyFields { span, fields } => RowError::TooManyFields {
            span: shifted(span, shift),
            fields,
        },
        RowError::NotUtf8 { span, field } => RowError::NotUtf8 {
            span: shifted(span, shift),
            field,
        },
    }
}

struct Columns {
    aircraft: usize,
    mass: usize,
    mach: usize,
    flight_level: usize,
    temperature: Option<usize>,
    climb: Option<usize>,
    tas_rate: Option<usize>,
    latitude: Option<usize>,
}

/// The cell `text` of column `name` read as `cell_number` reads it (a plain decimal
/// faster).
fn number(name: &str, text: &str) -> Result<f64, String> {
    match parse_plain_decimal(text) {
        Some(x) => Ok(x),
        None => cell_number(name, text),
    }
}

impl Columns {
    /// The columns of a header, or the error for a missing required one.
    fn of(headers: &csv::StringRecord) -> Result<Columns, String> {
        for name in REQUIRED {
            if !headers.iter().any(|h| h == name) {
                return Err(format!("input is missing the required column '{name}'"));
            }
        }
        let index = |name: &str| headers.iter().position(|h| h == name);
        Ok(Columns {
            aircraft: index("aircraft").unwrap_or(0),
            mass: index("mass_kg").unwrap_or(0),
            mach: index("mach").unwrap_or(0),
            flight_level: index("flight_level").unwrap_or(0),
            temperature: index("air_temperature_k"),
            climb: index("rate_of_climb_m_s"),
            tas_rate: index("tas_rate_m_s2"),
            latitude: index("latitude_deg"),
        })
    }

    fn state(&self, r: &csv::StringRecord) -> Result<(String, FlightState), String> {
        self.state_of(|i| r.get(i))
            .map(|(code, state)| (code.to_string(), state))
    }

    /// The aircraft code and state of a row whose field `i` is `get(i)`.
    fn state_of<'r>(
        &self,
        get: impl Fn(usize) -> Option<&'r str>,
    ) -> Result<(&'r str, FlightState), String> {
        let required = |i: usize, name: &str| -> Result<f64, String> {
            let s = get(i).unwrap_or("");
            if s.is_empty() {
                return Err(format!("{name} is empty"));
            }
            number(name, s)
        };
        let optional = |i: Option<usize>, name: &str| -> Result<Option<f64>, String> {
            match i.and_then(&get).unwrap_or("") {
                "" => Ok(None),
                s => number(name, s).map(Some),
            }
        };
        let code = get(self.aircraft).unwrap_or("");
        if code.is_empty() {
            return Err("aircraft is empty".into());
        }
        let state = FlightState {
            mass_kg: required(self.mass, "mass_kg")?,
            mach: required(self.mach, "mach")?,
            flight_level: required(self.flight_level, "flight_level")?,
            temperature: optional(self.temperature, "air_temperature_k")?
                .map_or(AirTemperature::Isa, AirTemperature::Kelvin),
            rate_of_climb_m_s: optional(self.climb, "rate_of_climb_m_s")?.unwrap_or(0.0),
            true_airspeed_rate_m_s2: optional(self.tas_rate, "tas_rate_m_s2")?.unwrap_or(0.0),
            tailwind_m_s: 0.0,
            tailwind_rate_m_s2: 0.0,
            latitude_deg: optional(self.latitude, "latitude_deg")?,
            ground_track: None,
        };
        Ok((code, state))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::number::tests::bits;

    /// `process` (the fast path, the CSV reader for blocks that are not plain) on one
    /// and two threads against `process_records` (the CSV reader throughout).
    fn same_bytes(input: &[u8]) {
        let db = AircraftDatabase::embedded();
        let options = ModelOptions::default();
        let mut slow = Vec::new();
        let want = process_records(db, &options, input, &mut slow);
        for threads in [1, 2, 3] {
            let mut fast = Vec::new();
            let got = process(db, &options, threads, input, &mut fast);
            assert_eq!(got, want, "{threads} threads");
            if fast != slow {
                let at = fast.iter().zip(&slow).position(|(a, b)| a != b);
                let at = at.unwrap_or(fast.len().min(slow.len()));
                let from = at.saturating_sub(200);
                panic!(
                    "{threads} threads: outputs differ at byte {at}:\n{}\n---\n{}",
                    String::from_utf8_lossy(&fast[from..(at + 200).min(fast.len())]),
                    String::from_utf8_lossy(&slow[from..(at + 200).min(slow.len())])
                );
            }
        }
    }

    /// `n` rows, mostly good, with every kind of bad row the fast path must write as
    /// the CSV path does (numbers that are not, out of range, unknown aircraft, short
    /// and long rows, white space, CRLF, blank lines, non-ASCII text).
    fn rows(n: usize, seed: u64) -> String {
        let mut next = bits(seed);
        let mut s = String::new();
        for i in 0..n {
            let x = (next() >> 11) as f64 / (1u64 << 53) as f64;
            match next() % 64 {
                0 => s.push_str("A320,abc,0.7,300\n"),
                1 => s.push('\n'),
                2 => s.push_str(" B738 , 60000 , 0.7 ,\t310 \r\n"),
                3 => s.push_str("A320,60000\n"),
                4 => s.push_str("XXXX,60000,0.7,300\n"),
                5 => s.push_str("A320,1e7,0.7,300\n"),
                6 => s.push_str("A320,60000,0.7,300,extra,fields\n"),
                7 => s.push_str(",60000,0.7,300\n"),
                8 => s.push_str("A320,,0.7,300\n"),
                9 => s.push_str("A320,60000,0.7,1e400\n"),
                10 => s.push_str("A320,6e4,inf,300\n"),
                11 => s.push_str("A320,60000,0.7,NaN\n"),
                12 => s.push_str("A320,60000,0.78,été\n"),
                13 => s.push_str("   \n"),
                14 => s.push_str("\r\n\r\n"),
                15 => s.push_str("A320,60000,0.7,\u{b}300\n"),
                16 => s.push_str(&format!(
                    "E190,{},0.0{},{}\n",
                    30_000.0 + 20_000.0 * x,
                    i % 10,
                    10.0 * x
                )),
                17 => s.push_str(&format!(
                    "A320,{},{:.3},{:e}\r\n",
                    65_000.0 * (1.0 + x),
                    0.8 + x,
                    390.0 * x
                )),
                _ => s.push_str(&format!(
                    "A320,{},{},{}\n",
                    40_000.0 + 40_000.0 * x,
                    0.3 + 0.5 * x,
                    400.0 * x
                )),
            }
        }
        s
    }

    const HEADER: &str = "aircraft,mass_kg,mach,flight_level\n";

    #[test]
    fn plain_blocks_give_the_csv_paths_bytes_on_one_and_two_threads() {
        // Over several blocks (rounds of two blocks on two threads, an odd last one).
        let plain = format!("{HEADER}{}", rows(150_000, 1));
        assert!(plain.len() > 5 * fast::BLOCK_BYTES);
        same_bytes(plain.as_bytes());
        // Columns in another order, optional ones, some empty.
        let mut wide = String::from(
            "note,flight_level,mach,aircraft,mass_kg,air_temperature_k,rate_of_climb_m_s,\
             tas_rate_m_s2,latitude_deg\n",
        );
        let mut next = bits(7);
        for i in 0..30_000 {
            let x = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let t = if i % 3 == 0 {
                String::new()
            } else {
                format!("{}", 200.0 + 60.0 * x)
            };
            let lat = if i % 5 == 0 {
                String::new()
            } else {
                format!("{}", 180.0 * x - 90.0)
            };
            wide.push_str(&format!(
                "n{i},{},{},B77W,{},{t},{},{},{lat}\n",
                100.0 + 300.0 * x,
                0.4 + 0.45 * x,
                200_000.0 + 150_000.0 * x,
                20.0 * x - 10.0,
                x - 0.5
            ));
        }
        same_bytes(wide.as_bytes());
    }

    #[test]
    fn blocks_that_are_not_plain_go_through_the_csv_reader_with_its_positions() {
        let mut next = bits(3);
        // Rows that only the CSV reader reads: quotes (one spanning lines), a lone CR,
        // invalid UTF-8 (with its line in the message), a long line (a warning), a
        // line over 1 MiB (a row error), a byte-order mark in mid-file.
        let odd: [&[u8]; 8] = [
            b"\"A320\",\"60000\",0.7,300\n",
            b"A320,60000,0.7,\"3\n00\"\n",
            b"A320,6\xff0000,0.7,300\n",
            b"A320\r60000,0.7,300\n",
            b"A320,60000,0.7,300\r",
            b"\xef\xbb\xbfA320,60000,0.7,300\n",
            b"A320,60000,0.7,\"300\n",
            b"A320,60000,0.7,300,\"x\"\"y\"\n",
        ];
        for (k, o) in odd.iter().enumerate() {
            let mut text = format!("{HEADER}{}", rows(40_000 + k * 7_000, k as u64)).into_bytes();
            text.extend_from_slice(o);
            text.extend_from_slice(rows(30_000, 100 + k as u64).as_bytes());
            same_bytes(&text);
        }
        // Long lines: a 20 KiB one (the CSV reader, no warning), a 70 KiB one (a
        // warning), a 3 MiB one (a row error), each between plain blocks.
        for long in [20_000, 70_000, 3 << 20] {
            let mut text = format!("{HEADER}{}", rows(50_000, long as u64)).into_bytes();
            text.extend_from_slice(b"A320,60000,0.7,300,");
            text.extend(std::iter::repeat_n(b'7', long));
            text.push(b'\n');
            text.extend(std::iter::repeat_n(b',', long));
            text.push(b'\n');
            text.extend_from_slice(rows(60_000, 9).as_bytes());
            same_bytes(&text);
        }
        // Random mixtures: plain rows with odd ones scattered, at random places.
        for seed in 0..6 {
            let mut text = HEADER.as_bytes().to_vec();
            for _ in 0..(3 + next() % 4) {
                text.extend_from_slice(rows((next() % 60_000) as usize, seed).as_bytes());
                text.extend_from_slice(odd[(next() % odd.len() as u64) as usize]);
            }
            same_bytes(&text);
        }
    }

    #[test]
    fn small_and_special_inputs_give_the_csv_paths_bytes() {
        for input in [
            "",
            "\n",
            HEADER,
            "aircraft,mass_kg,mach,flight_level",
            "aircraft,mass_kg,mach,flight_level\r",
            "aircraft,mass_kg,mach,flight_level\rA320,60000,0.7,300",
            "aircraft,mass_kg,mach,flight_level\r\nA320,60000,0.7,300\r\n\r\n",
            "\u{feff}aircraft,mass_kg,mach,flight_level\nA320,60000,0.7,300\n",
            "\n\n aircraft , mass_kg,mach,flight_level\n\nA320,60000,0.7,300",
            "\"aircraft\",mass_kg,mach,flight_level\nA320,60000,0.7,300",
            "aircraft,mass_kg,mach\nA320,60000,0.7\n",
            "aircraft,mass_kg,mach,flight_level\n\u{feff}A320,60000,0.7,300\n",
            "aircraft,mass_kg,mach,flight_level\nA320,60000,0.7,300\n\"",
        ] {
            same_bytes(input.as_bytes());
        }
    }
}
