//! `psmodel flight`: fuel, thrust and efficiency along a recorded or planned trajectory.
//!
//! A thin adapter: reads the CSV, hands each row to `psmodel::trajectory`, writes each
//! result next to its input columns as soon as it is ready (memory does not grow with
//! the file), and prints the summary.

use super::common::{csv_number, needs_quotes, write_csv_field, DatabaseArgs, OptionArgs};
use super::number::LineBuffer;
use psmodel::csv_rows::Row;
use psmodel::error::MessageValue;
use psmodel::flags::LimitFlags;
use psmodel::trajectory::process::{MASS_FLOOR_FRACTION, MAX_INITIAL_MASS_FRACTION};
use psmodel::trajectory::synthetic::SAMPLE_INITIAL_MASS_KG;
use psmodel::trajectory::{
    ColumnMap, FlightProcessor, PointOutput, Sample, Status, Summary, TrajectoryOptions,
};
use std::fmt::Write as _;
use std::io::{ErrorKind, Read, Write};
use std::path::PathBuf;

/// The embedded sample trajectory (see data/README.md and examples/make_sample_flight.rs).
pub const SAMPLE_FLIGHT_CSV: &str = include_str!("../../data/sample_flight.csv");

/// Arguments of `psmodel flight`.
#[derive(clap::Args)]
#[command(after_long_help = COLUMNS_HELP)]
pub struct Args {
    /// Trajectory CSV ('-' reads standard input). Without it: the embedded sample A320
    /// flight (data/sample_flight.csv), with --aircraft A320 and 68,000 kg by default.
    pub trajectory: Option<PathBuf>,
    /// ICAO type code, e.g. A320 (see `psmodel aircraft`).
    #[arg(long)]
    pub aircraft: Option<String>,
    /// Initial (take-off) mass, kg: the mass at the first row; with --lto and a record
    /// that starts airborne in a climb, the mass at the start of the take-off added
    /// before it (the first row then has this less the added fuel).
    #[arg(
        long,
        conflicts_with = "initial_mass_fraction",
        allow_negative_numbers = true
    )]
    pub initial_mass_kg: Option<f64>,
    /// Initial mass as a fraction of the maximum take-off mass (Eq. 49).
    #[arg(long, allow_negative_numbers = true)]
    pub initial_mass_fraction: Option<f64>,
    /// Below FL 30 use the Section 8 (ICAO LTO) fuel flows, and add the parts of the LTO
    /// cycle missing from the record with the ICAO times (the take-off before a record
    /// that starts in a climb, the approach after one that ends descending).
    #[arg(long)]
    pub lto: bool,
    /// Exclude points outside the operating envelope (footnote 12's relaxed limits) from
    /// the fuel integration, bridging them.
    #[arg(long)]
    pub filter_envelope: bool,
    /// Width of the centred local-regression window for the derivatives (dFL/dt, dV/dt,
    /// dV_w/dt), s.
    #[arg(long, default_value_t = psmodel::trajectory::DEFAULT_SMOOTHING_WINDOW_S, allow_negative_numbers = true)]
    pub smoothing_s: f64,
    /// Burn the ICAO idle fuel flow on the ground (taxi); default: no fuel on the ground
    /// (the take-off roll, found by its acceleration, always burns the take-off fuel flow).
    #[arg(long)]
    pub taxi_fuel: bool,
    /// Write every input row with the results appended ('-': standard output; the
    /// summary then goes to standard error).
    #[arg(short, long, value_name = "CSV")]
    pub output: Option<PathBuf>,
    /// Write the summary as JSON.
    #[arg(long, value_name = "FILE")]
    pub summary_json: Option<PathBuf>,
    /// Read the column NAME as the recognised column ROLE (e.g. --column
    /// alt=pressure_altitude_ft, --column gs=groundspeed_kt); repeatable.
    #[arg(long = "column", value_name = "NAME=ROLE")]
    pub columns: Vec<String>,
    /// Threads (default: one per core): with more than one, a file of more than 4 MiB is
    /// read, processed and written on three threads at once. The output is the same
    /// for any number.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Draw altitude, Mach, fuel flow, efficiency and mass against time (SVG).
    #[arg(long, value_name = "SVG")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub options: OptionArgs,
    #[command(flatten)]
    pub database: DatabaseArgs,
}

const COLUMNS_HELP: &str = "\
Input columns (recognised by name, units in the names; others are carried through):
  time:        time_s (s) | timestamp (ISO 8601, e.g. 2024-05-14T06:00:00Z or
               2021-10-07 13:45:04+00:00, or Unix s, or Unix ms from 1e11 on)
  altitude:    flight_level | pressure_altitude_ft | pressure_altitude_m
  speed:       mach | true_airspeed_m_s | true_airspeed_kt | calibrated_airspeed_kt |
               groundspeed_kt (needs track_deg; with the wind, Eq. 14)
  optional:    air_temperature_k | isa_deviation_k (default ISA);
               rate_of_climb_m_s (true) | vertical_rate_ft_min (pressure altitude rate,
               Eq. 15) (default: derived from the altitude series);
               wind_speed_m_s + wind_direction_deg (from) | wind_u_m_s + wind_v_m_s;
               latitude_deg (local gravity, Eotvos); heading_deg; track_deg
               on_ground (true/false, True/False, 1/0: ground rows burn no airborne fuel)
  ADS-B export names (traffic, OpenSky, pyopensky): altitude (barometric ft),
  groundspeed (kt), track, vertical_rate (ft/min), onground, heading, latitude,
  longitude; geoaltitude is carried through. --column NAME=ROLE maps any other name.
  When a group has several columns, the first in the order above is used.
Output columns (after the input columns):
  mach, true_airspeed_m_s, rate_of_climb_m_s, lift_coefficient, drag_coefficient,
  lift_to_drag, thrust_n, overall_efficiency_in_service (Eq. 66), fuel_flow_kg_s,
  mass_kg, fuel_burned_kg (cumulative in the flight), flight (1, 2, ...: a record is
  split at its ground stops), phase, limits, status
  Input cells are copied as they are. A row with fewer fields than the header is
  padded with empty cells, extra fields are kept after the status column; either way
  its status ends in |field_count=N (header M).
See docs/flight.md for the statuses, the phases and the smoothing.";

/// Output columns appended after the input columns.
pub const OUTPUT_COLUMNS: [&str; 15] = [
    "mach",
    "true_airspeed_m_s",
    "rate_of_climb_m_s",
    "lift_coefficient",
    "drag_coefficient",
    "lift_to_drag",
    "thrust_n",
    "overall_efficiency_in_service",
    "fuel_flow_kg_s",
    "mass_kg",
    "fuel_burned_kg",
    "flight",
    "phase",
    "limits",
    "status",
];

/// The output values of one point, in `OUTPUT_COLUMNS` order.
pub fn output_fields(o: &PointOutput) -> [String; 15] {
    let [a, b, c, d, e, f, g, h, i, j, k] = output_numbers(o).map(csv_number);
    [
        a,
        b,
        c,
        d,
        e,
        f,
        g,
        h,
        i,
        j,
        k,
        o.flight.to_string(),
        o.phase.to_string(),
        o.limits.to_string(),
        o.status.to_string(),
    ]
}

/// The numbers of `OUTPUT_COLUMNS` (all but the last four), in order.
pub fn output_numbers(o: &PointOutput) -> [f64; 11] {
    [
        o.mach,
        o.true_airspeed_m_s,
        o.rate_of_climb_m_s,
        o.lift_coefficient,
        o.drag_coefficient,
        o.lift_to_drag,
        o.thrust_n,
        o.overall_efficiency_in_service,
        o.fuel_flow_kg_s,
        o.mass_kg,
        o.fuel_burned_kg,
    ]
}

pub fn run(args: &Args) -> Result<(), String> {
    let db = args.database.load()?;
    let sample = args.trajectory.is_none();
    let code = match (&args.aircraft, sample) {
        (Some(c), _) => c.clone(),
        (None, true) => "A320".to_string(),
        (None, false) => {
            return Err(
                "--aircraft is required with a trajectory file (e.g. --aircraft A320)".into(),
            )
        }
    };
    let aircraft = db.get(&code).map_err(|e| e.to_string())?;
    let mtom = aircraft.mtom_kg;
    let (lo, hi) = (MASS_FLOOR_FRACTION, MAX_INITIAL_MASS_FRACTION);
    let initial_mass_kg = match (args.initial_mass_kg, args.initial_mass_fraction) {
        (Some(m), _) => {
            if !(m.is_finite() && m >= lo * mtom && m <= hi * mtom) {
                let m = MessageValue(m);
                return Err(format!(
                    "--initial-mass-kg = {m} is invalid (allowed: {:.0} to {:.0} kg, {lo} to {hi} times the {code} MTOM of {mtom:.0} kg)",
                    lo * mtom,
                    hi * mtom
                ));
            }
            m
        }
        (None, Some(f)) => {
            if !(f.is_finite() && (lo..=hi).contains(&f)) {
                let f = MessageValue(f);
                return Err(format!(
                    "--initial-mass-fraction = {f} is invalid (allowed: {lo} to {hi} of MTOM)"
                ));
            }
            f * mtom
        }
        (None, None) if sample => SAMPLE_INITIAL_MASS_KG,
        (None, None) => return Err("give --initial-mass-kg or --initial-mass-fraction".into()),
    };
    let w = args.smoothing_s;
    if !(w.is_finite() && (0.0..=3600.0).contains(&w)) {
        let w = MessageValue(w);
        return Err(format!(
            "--smoothing-s = {w} is invalid (allowed: 0 to 3600 s; 0 means no smoothing)"
        ));
    }
    let options = TrajectoryOptions {
        model: args.options.options()?,
        smoothing_window_s: w,
        lto: args.lto,
        filter_envelope: args.filter_envelope,
        taxi_fuel: args.taxi_fuel,
    };
    let input: Box<dyn Read + Send> = match &args.trajectory {
        None => Box::new(SAMPLE_FLIGHT_CSV.as_bytes()),
        Some(p) if p.as_os_str() == "-" => Box::new(std::io::stdin()),
        Some(p) => Box::new(std::fs::File::open(p).map_err(|e| format!("{}: {e}", p.display()))?),
    };
    let threads = match args.threads {
        Some(0) => return Err("--threads = 0 is invalid (allowed: 1 or more)".into()),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    // A small file (or the sample) is quicker on one thread than the threads are to
    // start; standard input may be large.
    let small = match &args.trajectory {
        None => true,
        Some(p) if p.as_os_str() == "-" => false,
        Some(p) => std::fs::metadata(p).is_ok_and(|m| m.is_file() && m.len() < PIPELINE_MIN_BYTES),
    };
    let threads = if small { 1 } else { threads };
    let to_stdout = args.output.as_ref().is_some_and(|p| p.as_os_str() == "-");
    let output: Option<Box<dyn Write + Send>> = match &args.output {
        Some(_) if to_stdout => Some(Box::new(std::io::BufWriter::new(std::io::stdout()))),
        Some(p) => Some(Box::new(std::io::BufWriter::new(
            std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?,
        ))),
        None => None,
    };
    let mut plot = args
        .plot
        .as_ref()
        .map(|_| super::plot::ProfileSeries::default());
    let mut roles = Vec::new();
    for c in &args.columns {
        match c.split_once('=') {
            Some((name, role)) if !name.trim().is_empty() => {
                roles.push((name.trim().to_string(), role.trim().to_string()))
            }
            _ => {
                return Err(format!(
                    "--column {c}: expected NAME=ROLE, e.g. alt=pressure_altitude_ft"
                ))
            }
        }
    }
    let run = Run {
        aircraft,
        initial_mass_kg,
        options,
        roles: &roles,
        threads,
    };
    let summary = process(&run, input, output, |o| {
        if let Some(p) = plot.as_mut() {
            p.push(o);
        }
    })?;
    if let Some(p) = &args.summary_json {
        let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
        std::fs::write(p, text + "\n").map_err(|e| format!("{}: {e}", p.display()))?;
    }
    if let (Some(path), Some(series)) = (&args.plot, &plot) {
        super::plot::draw_profile(path, series, &summary)?;
    }
    let table = summary.to_table();
    if to_stdout {
        write_ignoring_broken_pipe(&mut std::io::stderr().lock(), &table)
    } else {
        write_ignoring_broken_pipe(&mut std::io::stdout().lock(), &table)
    }
}

/// Writes `text`; a reader that has gone away (`psmodel flight | head -3`) is not an
/// error.
pub fn write_ignoring_broken_pipe(w: &mut impl Write, text: &str) -> Result<(), String> {
    match w.write_all(text.as_bytes()).and_then(|()| w.flush()) {
        Err(e) if e.kind() != ErrorKind::BrokenPipe => Err(format!("writing the output: {e}")),
        _ => Ok(()),
    }
}

/// Streams `input` through the trajectory processor into `output` (if any); `each`
/// sees every result in order. Returns the summary. Fails only on a whole-file problem
/// (unreadable file, unusable header, an output that cannot be written); bad rows get a
/// status. Every input cell is written back byte for byte (a cell that is not UTF-8
/// reads as missing).
///
/// With `threads` > 1 the reading (and parsing) of the rows, the trajectory processing
/// and the writing of the output rows run on three threads, handing blocks of rows
/// through bounded queues; the output bytes are the same as on one thread (tested).
pub fn process<R: Read + Send, W: Write + Send>(
    run: &Run<'_>,
    input: R,
    output: Option<W>,
    mut each: impl FnMut(&PointOutput),
) -> Result<Summary, String> {
    let &Run {
        aircraft,
        initial_mass_kg,
        options,
        roles,
        threads,
    } = run;
    // Bounded rows (psmodel::csv_rows): memory follows the data, not the longest row, and
    // a row over 1 MiB is a row of its own with a status, never an abort.
    let mut reader = psmodel::csv_rows::CsvRows::new(std::io::BufReader::new(input));
    match reader
        .next_row()
        .map_err(|e| format!("reading the header: {e}"))?
    {
        None => return Err("the trajectory is empty: it has no header row".into()),
        Some(Err(e)) => return Err(format!("reading the header: {e}")),
        Some(Ok(_)) => {}
    }
    let headers: Vec<Vec<u8>> = reader.row().iter().map(<[u8]>::to_vec).collect();
    let names: Vec<String> = headers
        .iter()
        .map(|h| String::from_utf8_lossy(h).into_owned())
        .collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let map = ColumnMap::with_roles(&refs, roles).map_err(|e| e.to_string())?;
    for note in &map.notes {
        eprintln!("psmodel flight: {note}");
    }
    let mut writer = output.map(|w| RowWriter {
        output: w,
        lines: Vec::with_capacity(RowWriter::<W>::BLOCK_BYTES + 4096),
        texts: LastTexts::default(),
        width: headers.len(),
    });
    let mut header: Vec<&[u8]> = headers.iter().map(Vec::as_slice).collect();
    header.extend(OUTPUT_COLUMNS.iter().map(|c| c.as_bytes()));
    RowWriter::write_or_stop(&mut writer, |line, _| {
        for (i, name) in header.iter().enumerate() {
            if i > 0 {
                line.push(b',');
            }
            write_csv_field(line, name);
        }
        line.push(b'\n');
    })?;
    let mut processor: FlightProcessor<InputCells> =
        FlightProcessor::new(aircraft, initial_mass_kg, options).map_err(|e| e.to_string())?;
    let mut rows = RowReader {
        reader,
        map,
        width: headers.len(),
        odd_rows: 0,
        warnings: Vec::new(),
    };
    if threads > 1 {
        rows = pipelined(&mut processor, rows, writer, &mut each)?;
    } else {
        // The cells' buffers of rows written, for the rows to come: no allocation per row.
        let mut spare: Vec<Vec<u8>> = Vec::new();
        let mut write_ready = |p: &mut FlightProcessor<InputCells>,
                               w: &mut Option<RowWriter<W>>,
                               spare: &mut Vec<Vec<u8>>|
         -> Result<(), String> {
            while let Some((o, cells)) = p.next_output() {
                each(&o);
                RowWriter::write_row(w, &o, &cells)?;
                spare.push(cells.text);
            }
            Ok(())
        };
        while let Some((sample, cells)) = rows.next(&mut spare)? {
            processor.push(sample, cells);
            write_ready(&mut processor, &mut writer, &mut spare)?;
        }
        processor.finish();
        write_ready(&mut processor, &mut writer, &mut spare)?;
        RowWriter::finish(writer)?;
    }
    let mut summary = processor.summary().clone();
    const SHOWN: usize = 5;
    let more = rows.warnings.len().saturating_sub(SHOWN);
    summary
        .warnings
        .extend(rows.warnings.into_iter().take(SHOWN));
    if more > 0 {
        summary
            .warnings
            .push(format!("{more} more rows with the same kinds of problems"));
    }
    if rows.odd_rows > 0 {
        summary.warnings.push(format!(
            "{} rows do not have the header's {} fields (status field_count): \
             short rows are padded with empty cells, extra fields are kept after the status column",
            rows.odd_rows, rows.width
        ));
    }
    Ok(summary)
}

/// What `process` runs: the aircraft, its initial mass, the options, the column roles
/// given (`--column NAME=ROLE`) and the threads.
pub struct Run<'a> {
    pub aircraft: &'a psmodel::Aircraft,
    pub initial_mass_kg: f64,
    pub options: TrajectoryOptions,
    pub roles: &'a [(String, String)],
    pub threads: usize,
}

/// The rows of a trajectory after its header, each read into its sample and its input
/// cells, with the warnings of the rows read.
struct RowReader<R> {
    reader: psmodel::csv_rows::CsvRows<std::io::BufReader<R>>,
    map: ColumnMap,
    /// The header's fields.
    width: usize,
    /// Rows whose field count is not the header's.
    odd_rows: u64,
    warnings: Vec<String>,
}

impl<R: Read> RowReader<R> {
    /// The next row (its cells in a buffer from `spare` if there is one), `None` at the
    /// end; `Err` when the input cannot be read.
    fn next(&mut self, spare: &mut Vec<Vec<u8>>) -> Result<Option<(Sample, InputCells)>, String> {
        let row = self
            .reader
            .next_row()
            .map_err(|e| format!("reading the trajectory: {e}"))?;
        let sample = match row {
            None => return Ok(None),
            Some(Ok(span)) => {
                if let Some(w) = span.quote_warning() {
                    self.warnings.push(w);
                }
                let row = self.reader.row();
                if row.len() != self.width {
                    self.odd_rows += 1;
                }
                self.map.parse_row_bytes(|i| row.get(i))
            }
            // Not read: the row keeps its place, with no time (status invalid_time).
            Some(Err(e)) => {
                self.warnings
                    .push(format!("{e} (its output row has status invalid_time)"));
                Sample::new(
                    f64::NAN,
                    f64::NAN,
                    psmodel::trajectory::Speed::Mach(f64::NAN),
                )
            }
        };
        let text = spare.pop().unwrap_or_default();
        let cells = InputCells::of(self.reader.row(), self.width, text);
        Ok(Some((sample, cells)))
    }
}

/// Files smaller than this are read on one thread.
const PIPELINE_MIN_BYTES: u64 = 4 << 20;

/// Rows handed between the threads of `pipelined` at a time.
const PIPELINE_BLOCK_ROWS: usize = 512;
/// Blocks waiting in each queue between two threads, at most.
const PIPELINE_QUEUE_BLOCKS: usize = 4;

/// A block of rows going round the threads of `pipelined`: the reader fills `inputs`
/// (with the cells' buffers from `spare`), the processor moves them through the
/// trajectory and puts the results ready into `outputs`, the writer writes them and
/// keeps their cells' buffers in `spare` for the reader.
#[derive(Default)]
struct Block {
    inputs: Vec<(Sample, InputCells)>,
    outputs: Vec<(PointOutput, InputCells)>,
    spare: Vec<Vec<u8>>,
}

/// The loop of `process` on three threads: this one runs the processor (and `each`), a
/// reader thread reads the rows, a writer thread writes the results. The queues between
/// them are bounded; the blocks go round (no allocation per block once they are there).
/// An error on one thread ends the others: a thread whose neighbour has gone stops.
/// Returns the reader, for its warnings.
fn pipelined<R: Read + Send, W: Write + Send>(
    processor: &mut FlightProcessor<InputCells>,
    mut rows: RowReader<R>,
    mut writer: Option<RowWriter<W>>,
    each: &mut impl FnMut(&PointOutput),
) -> Result<RowReader<R>, String> {
    use std::sync::mpsc::{channel, sync_channel};
    let (to_processor, from_reader) = sync_channel::<Block>(PIPELINE_QUEUE_BLOCKS);
    let (to_writer, from_processor) = sync_channel::<Block>(PIPELINE_QUEUE_BLOCKS);
    // Unbounded, but only the blocks made go round: the reader makes a block when none
    // has come back, and the bounded queues hold the rest.
    let (to_reader, from_writer) = channel::<Block>();
    std::thread::scope(|scope| {
        let reading = scope.spawn(move || -> Result<RowReader<R>, String> {
            loop {
                let mut block = from_writer.try_recv().unwrap_or_default();
                while block.inputs.len() < PIPELINE_BLOCK_ROWS {
                    match rows.next(&mut block.spare)? {
                        Some(row) => block.inputs.push(row),
                        None => {
                            // The last rows; a processor that has gone has its own error.
                            let _ = to_processor.send(block);
                            return Ok(rows);
                        }
                    }
                }
                if to_processor.send(block).is_err() {
                    return Ok(rows);
                }
            }
        });
        let writing = scope.spawn(move || -> Result<(), String> {
            for mut block in from_processor {
                for (o, cells) in block.outputs.drain(..) {
                    RowWriter::write_row(&mut writer, &o, &cells)?;
                    block.spare.push(cells.text);
                }
                // A reader that has ended needs no more blocks.
                let _ = to_reader.send(block);
            }
            RowWriter::finish(writer)
        });
        // Hands the results ready on to the writer in `block`; `false` if it has gone.
        let mut hand_on = |mut block: Block, p: &mut FlightProcessor<InputCells>| {
            while let Some((o, cells)) = p.next_output() {
                each(&o);
                block.outputs.push((o, cells));
            }
            to_writer.send(block).is_ok()
        };
        let mut writer_gone = false;
        for mut block in &from_reader {
            let mut inputs = std::mem::take(&mut block.inputs);
            for (sample, cells) in inputs.drain(..) {
                processor.push(sample, cells);
            }
            block.inputs = inputs;
            if !hand_on(block, processor) {
                writer_gone = true;
                break;
            }
        }
        // The reader has ended (or the writer has gone: then the reader stops at its
        // next block, as this end of its queue is dropped).
        drop(from_reader);
        let read = reading
            .join()
            .map_err(|_| String::from("the reader thread failed"))?;
        if read.is_ok() && !writer_gone {
            processor.finish();
            // A writer that has gone has its own error, returned below.
            let _ = hand_on(Block::default(), processor);
        }
        drop(to_writer);
        let written = writing
            .join()
            .map_err(|_| String::from("the writer thread failed"))?;
        // A write error first: a reader stopped by it has no error of its own.
        written?;
        read
    })
}

/// The input cells of a row as CSV text, kept with the row until its results are
/// written, in a buffer reused from a row written before (a clone of the reader's row
/// would carry the capacity of the longest row read so far, a new one an allocation).
pub struct InputCells {
    /// The first `width` cells (padded with empty ones), each followed by a comma, then
    /// the cells beyond the header's, each after a comma.
    text: Vec<u8>,
    /// Where the cells beyond the header's start in `text`.
    head: usize,
    /// The fields the row had.
    fields: usize,
}

impl InputCells {
    fn of(row: Row<'_>, width: usize, mut text: Vec<u8>) -> InputCells {
        text.clear();
        match row.plain_line() {
            // A plain line is its cells as the CSV writer writes them.
            Some(line) if row.len() <= width => {
                text.extend_from_slice(line);
                text.resize(text.len() + width + 1 - row.len(), b',');
            }
            _ if row.iter().any(needs_quotes) => {
                for i in 0..width {
                    write_csv_field(&mut text, row.get(i).unwrap_or(b""));
                    text.push(b',');
                }
            }
            _ => {
                let mut gathered = LineBuffer::default();
                for i in 0..width {
                    gathered.push_bytes(&mut text, row.get(i).unwrap_or(b""));
                    gathered.push(&mut text, b',');
                }
                gathered.flush(&mut text);
            }
        }
        let head = text.len();
        for i in width..row.len() {
            text.push(b',');
            write_csv_field(&mut text, row.get(i).unwrap_or(b""));
        }
        InputCells {
            text,
            head,
            fields: row.len(),
        }
    }
}

/// Writes the output rows, gathered in blocks; stops writing (not the run) when the
/// reader has gone (`-o - | head`).
struct RowWriter<W> {
    output: W,
    /// The lines not yet written.
    lines: Vec<u8>,
    /// The texts of the last limits and status written.
    texts: LastTexts,
    /// The header's fields.
    width: usize,
}

impl<W: Write> RowWriter<W> {
    /// Lines are written in blocks of about this size.
    const BLOCK_BYTES: usize = 1 << 16;

    /// Adds the line `fill` makes, if the writer is still there.
    #[inline]
    fn write_or_stop(
        writer: &mut Option<RowWriter<W>>,
        fill: impl FnOnce(&mut Vec<u8>, &mut LastTexts),
    ) -> Result<(), String> {
        let Some(w) = writer.as_mut() else {
            return Ok(());
        };
        fill(&mut w.lines, &mut w.texts);
        if w.lines.len() >= Self::BLOCK_BYTES {
            Self::write_block(writer)?;
        }
        Ok(())
    }

    /// Adds the output row of a result: its input cells as read (padded to the header's
    /// width), the results, then any fields beyond the header's.
    #[inline]
    fn write_row(
        writer: &mut Option<RowWriter<W>>,
        o: &PointOutput,
        cells: &InputCells,
    ) -> Result<(), String> {
        let Some(width) = writer.as_ref().map(|w| w.width) else {
            return Ok(());
        };
        Self::write_or_stop(writer, |line, texts| {
            line.extend_from_slice(&cells.text[..cells.head]);
            let odd = (cells.fields != width).then_some((cells.fields, width));
            write_output_fields(line, texts, o, odd);
            line.extend_from_slice(&cells.text[cells.head..]);
            line.push(b'\n');
        })
    }

    fn write_block(writer: &mut Option<RowWriter<W>>) -> Result<(), String> {
        let Some(w) = writer.as_mut() else {
            return Ok(());
        };
        let result = w.output.write_all(&w.lines);
        w.lines.clear();
        match result {
            Err(e) if e.kind() == ErrorKind::BrokenPipe => *writer = None,
            Err(e) => return Err(format!("writing the output: {e}")),
            Ok(()) => {}
        }
        Ok(())
    }

    /// Writes the last lines and flushes.
    fn finish(mut writer: Option<RowWriter<W>>) -> Result<(), String> {
        Self::write_block(&mut writer)?;
        if let Some(mut w) = writer {
            if let Err(e) = w.output.flush() {
                if e.kind() != ErrorKind::BrokenPipe {
                    return Err(format!("writing the output: {e}"));
                }
            }
        }
        Ok(())
    }
}

/// A row's field count and the header's, when they differ.
type FieldCount = Option<(usize, usize)>;

/// The CSV text of the last limits and status written, reused while they repeat (as
/// they do along a flight).
#[derive(Default)]
struct LastTexts {
    limits: Option<(LimitFlags, Vec<u8>)>,
    /// The status, the row's odd field count (`write_output_fields`) and their text.
    status: Option<(Status, FieldCount, Vec<u8>)>,
    scratch: String,
    /// The line's pieces (kept from line to line: its array is not set to zero for
    /// each).
    gathered: LineBuffer,
}

/// The values of `output_fields`, comma-separated, as the CSV writer writes them
/// (numbers by `write_f64`, the text of `csv_number`), the status followed by
/// `|field_count=N (header M)` for a row of N fields.
fn write_output_fields(
    line: &mut Vec<u8>,
    texts: &mut LastTexts,
    o: &PointOutput,
    field_count: FieldCount,
) {
    let gathered = &mut texts.gathered;
    for x in output_numbers(o) {
        if x.is_finite() {
            gathered.push_f64(line, x);
        }
        gathered.push(line, b',');
    }
    // The flight's number and the phase's name: the text of their `Display`.
    let mut digits = [0u8; 10];
    gathered.push_bytes(line, decimal_digits(o.flight, &mut digits));
    gathered.push(line, b',');
    gathered.push_bytes(line, o.phase.name().as_bytes());
    gathered.push(line, b',');
    let scratch = &mut texts.scratch;
    match &texts.limits {
        Some((limits, text)) if *limits == o.limits => gathered.push_bytes(line, text),
        _ => {
            scratch.clear();
            let _ = write!(scratch, "{}", o.limits);
            let mut text = Vec::new();
            write_csv_field(&mut text, scratch.as_bytes());
            gathered.push_bytes(line, &text);
            texts.limits = Some((o.limits, text));
        }
    }
    gathered.push(line, b',');
    match &texts.status {
        // A detail holds numbers (0 and -0 are equal, their texts not): never reused.
        Some((status, count, text))
            if o.status.detail.is_none() && *status == o.status && *count == field_count =>
        {
            gathered.push_bytes(line, text)
        }
        _ => {
            scratch.clear();
            let _ = write!(scratch, "{}", o.status);
            if let Some((fields, width)) = field_count {
                let _ = write!(scratch, "|field_count={fields} (header {width})");
            }
            let mut text = Vec::new();
            write_csv_field(&mut text, scratch.as_bytes());
            gathered.push_bytes(line, &text);
            texts.status = Some((o.status, field_count, text));
        }
    }
    gathered.flush(line);
}

/// The decimal digits of `n` (its `Display`), written at the end of `room`.
fn decimal_digits(mut n: u32, room: &mut [u8; 10]) -> &[u8] {
    let mut start = room.len();
    loop {
        start -= 1;
        room[start] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            return &room[start..];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_digits_are_the_display_of_u32() {
        let mut next = crate::number::tests::bits(11);
        for n in [0, 1, 9, 10, 99, 100, 4_294_967_295]
            .into_iter()
            .chain((0..10_000).map(|_| {
                let b = next();
                (b as u32) >> (b >> 59)
            }))
        {
            let mut room = [0; 10];
            assert_eq!(decimal_digits(n, &mut room), n.to_string().as_bytes());
        }
    }

    #[test]
    fn phase_names_are_their_display_and_need_no_quotes() {
        for phase in psmodel::trajectory::Phase::ALL {
            assert_eq!(phase.name(), phase.to_string());
            let mut quoted = Vec::new();
            write_csv_field(&mut quoted, phase.name().as_bytes());
            assert_eq!(quoted, phase.name().as_bytes());
        }
    }

    /// A pipe whose reader has gone after `room` bytes.
    struct ClosedAfter {
        room: usize,
    }

    impl Write for ClosedAfter {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.room == 0 {
                return Err(std::io::Error::from(ErrorKind::BrokenPipe));
            }
            let n = buf.len().min(self.room);
            self.room -= n;
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_closed_reader_ends_the_writing_not_the_run() {
        assert_eq!(
            write_ignoring_broken_pipe(&mut ClosedAfter { room: 10 }, "Flight summary\n..."),
            Ok(())
        );
        let a320 = psmodel::AircraftDatabase::embedded().get("A320").unwrap();
        for threads in [1, 2] {
            let run = Run {
                aircraft: a320,
                initial_mass_kg: SAMPLE_INITIAL_MASS_KG,
                options: TrajectoryOptions::default(),
                roles: &[],
                threads,
            };
            let mut seen = 0;
            let output = Some(ClosedAfter { room: 3000 });
            let summary =
                process(&run, SAMPLE_FLIGHT_CSV.as_bytes(), output, |_| seen += 1).unwrap();
            assert_eq!((summary.points, seen), (6661, 6661), "{threads} threads");
            assert!(summary.trip_fuel_kg > 4000.0);
        }
    }
}
