//! `psmodel fleet`: a fuel and emissions inventory of many flights in one run.
//!
//! A thin adapter over `psmodel::fleet`. The calling thread reads every file in blocks
//! of plain lines; the workers parse the blocks (`read`) and run the flights
//! (`run_flight`); the calling thread puts the parsed rows together into flights
//! (`FlightAssembler`) in the input's order and hands each finished flight out; a
//! writing thread puts the outcomes back into the order the flights finished in (the
//! same for any number of threads) and writes the flights table, the points and the
//! inventory. With one thread, all of it runs on the calling thread.

use super::common::{csv_number, write_csv_field, DatabaseArgs, OptionArgs};
use super::flight::{output_fields, output_numbers, OUTPUT_COLUMNS};
use super::number::write_f64;
use super::table_output::{Kind, TableSink};
use psmodel::error::MessageValue;
use psmodel::fleet::assemble::DEFAULT_SILENCE_S;
use psmodel::fleet::{
    run_flight, EmissionIndices, FleetData, FleetOptions, FlightResult, MassEstimateRule, MassRule,
    MassTable, TypeTable,
};
use psmodel::trajectory::{PointOutput, TrajectoryOptions};
use read::{read_all, Done, Exec, Job, Layout, Parsed, Spare, Split};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::panic::AssertUnwindSafe;
use std::path::PathBuf;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::Instant;

mod read;

/// Arguments of `psmodel fleet`.
#[derive(clap::Args)]
#[command(after_long_help = FLEET_HELP)]
pub struct Args {
    /// Trajectory files of many flights: CSV, gzip-compressed CSV (.gz) or Parquet
    /// (.parquet), with the columns of `psmodel flight` plus the flight id and type
    /// columns. Rows of many aircraft may be interleaved in time.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Columns that together identify a flight, comma-separated (default: flight_id if
    /// present, else icao24 and callsign, else icao24).
    #[arg(long, value_delimiter = ',')]
    pub flight_id: Vec<String>,
    /// Column with each flight's ICAO type designator.
    #[arg(long, default_value = "typecode")]
    pub aircraft_column: String,
    /// ICAO type of flights without a type column or value.
    #[arg(long)]
    pub aircraft: Option<String>,
    /// Initial mass of every flight as a fraction of its type's MTOM (Eq. 49).
    #[arg(long, conflicts_with_all = ["mass_column", "estimate_mass"], allow_negative_numbers = true)]
    pub initial_mass_fraction: Option<f64>,
    /// Column with each flight's initial mass, kg (flights without a value: 0.8 MTOM).
    #[arg(long, conflicts_with = "estimate_mass")]
    pub mass_column: Option<String>,
    /// Estimate each flight's take-off mass from its own trip (the default; see
    /// docs/fleet.md).
    #[arg(long)]
    pub estimate_mass: bool,
    /// Payload as a fraction of the maximum payload, for --estimate-mass.
    #[arg(long, default_value_t = MassEstimateRule::default().load_factor)]
    pub load_factor: f64,
    /// A flight ends when its aircraft has been silent this long in record time, s.
    #[arg(long, default_value_t = DEFAULT_SILENCE_S)]
    pub silence_s: f64,
    /// Flights table (one row per flight; '-' standard output).
    #[arg(short, long, value_name = "CSV")]
    pub output: Option<PathBuf>,
    /// Every point's result, flight by flight.
    #[arg(long, value_name = "CSV")]
    pub points: Option<PathBuf>,
    /// The inventory as JSON.
    #[arg(long, value_name = "FILE")]
    pub summary_json: Option<PathBuf>,
    /// Worker threads (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// CO2 emission index, kg per kg of fuel.
    #[arg(long, default_value_t = EmissionIndices::default().co2_kg_per_kg)]
    pub ei_co2: f64,
    /// H2O emission index, kg per kg of fuel.
    #[arg(long, default_value_t = EmissionIndices::default().h2o_kg_per_kg)]
    pub ei_h2o: f64,
    /// SO2 emission index, kg per kg of fuel.
    #[arg(long, default_value_t = EmissionIndices::default().so2_kg_per_kg)]
    pub ei_so2: f64,
    /// As in `psmodel flight`.
    #[arg(long)]
    pub lto: bool,
    /// As in `psmodel flight`.
    #[arg(long)]
    pub filter_envelope: bool,
    /// As in `psmodel flight`.
    #[arg(long, default_value_t = psmodel::trajectory::DEFAULT_SMOOTHING_WINDOW_S, allow_negative_numbers = true)]
    pub smoothing_s: f64,
    /// As in `psmodel flight`.
    #[arg(long)]
    pub taxi_fuel: bool,
    #[command(flatten)]
    pub options: OptionArgs,
    #[command(flatten)]
    pub database: DatabaseArgs,
}

const FLEET_HELP: &str = "\
Each flight goes through the processing of `psmodel flight` (see its --help for the
trajectory columns). Flights are told apart by --flight-id; types come from
--aircraft-column (ICAO designators: modelled types, synonyms from
data/aircraft_synonyms.csv, others reported as not_modelled / unknown_type).
Flights table columns:
  flight_id, flight (1, 2, … within a record split at ground stops), icao24, callsign, typecode, aircraft (modelled type used),
  type_resolution, start_time, end_time, duration_s, distance_km, initial_mass_kg,
  mass_source, trip_fuel_kg, co2_kg, h2o_kg, so2_kg, points, points_computed,
  points_bridged, status, reason
See docs/fleet.md for the method, the mass estimate and the emission indices.";

/// Columns of the flights table, with their kinds (for Parquet output).
pub const FLIGHT_COLUMNS: [(&str, Kind); 22] = [
    ("flight_id", Kind::Text),
    ("flight", Kind::Integer),
    ("icao24", Kind::Text),
    ("callsign", Kind::Text),
    ("typecode", Kind::Text),
    ("aircraft", Kind::Text),
    ("type_resolution", Kind::Text),
    ("start_time", Kind::Text),
    ("end_time", Kind::Text),
    ("duration_s", Kind::Number),
    ("distance_km", Kind::Number),
    ("initial_mass_kg", Kind::Number),
    ("mass_source", Kind::Text),
    ("trip_fuel_kg", Kind::Number),
    ("co2_kg", Kind::Number),
    ("h2o_kg", Kind::Number),
    ("so2_kg", Kind::Number),
    ("points", Kind::Integer),
    ("points_computed", Kind::Integer),
    ("points_bridged", Kind::Integer),
    ("status", Kind::Text),
    ("reason", Kind::Text),
];

/// Columns of the points table: the flight's identity, the time and flight level, then
/// the output columns of `psmodel flight` (numbers but for the last three).
fn point_columns() -> Vec<(&'static str, Kind)> {
    let mut c = vec![
        ("flight_id", Kind::Text),
        ("icao24", Kind::Text),
        ("callsign", Kind::Text),
        ("time_s", Kind::Number),
        ("flight_level", Kind::Number),
    ];
    c.extend(OUTPUT_COLUMNS.iter().map(|&name| {
        let text = matches!(name, "phase" | "limits" | "status");
        (name, if text { Kind::Text } else { Kind::Number })
    }));
    c
}

/// Writes one row of the points table: a CSV file from `line` (no allocation), a
/// Parquet one from the same text as strings.
fn write_point(
    w: &mut TableSink,
    line: &mut PointLine,
    ids: &[String; 4],
    o: &PointOutput,
) -> Result<(), String> {
    if w.is_csv() {
        line.fill(ids, o);
        return w.write_csv_line(&line.text).map(|_| ());
    }
    let mut row = vec![
        ids[0].clone(),
        ids[1].clone(),
        ids[2].clone(),
        csv_number(o.time_s),
        csv_number(o.flight_level),
    ];
    row.extend(output_fields(o));
    w.write_row(&row)
}

/// One CSV line of the points table, kept from row to row (no allocation per point):
/// the ids as the CSV writer writes them, the numbers' text of `csv_number` (never
/// quoted) and the words of `output_fields`.
#[derive(Default)]
struct PointLine {
    text: Vec<u8>,
    /// One label's text, before it is quoted if need be.
    label: Vec<u8>,
}

impl PointLine {
    fn fill(&mut self, ids: &[String; 4], o: &PointOutput) {
        use std::io::Write;
        let (text, label) = (&mut self.text, &mut self.label);
        text.clear();
        for id in &ids[..3] {
            write_csv_field(text, id.as_bytes());
            text.push(b',');
        }
        let numbers = [o.time_s, o.flight_level];
        for x in numbers.into_iter().chain(output_numbers(o)) {
            if x.is_finite() {
                write_f64(text, x);
            }
            text.push(b',');
        }
        let labels: [&dyn std::fmt::Display; 4] = [&o.flight, &o.phase, &o.limits, &o.status];
        for (k, shown) in labels.into_iter().enumerate() {
            label.clear();
            let _ = write!(label, "{shown}");
            write_csv_field(text, label);
            text.push(if k == 3 { b'\n' } else { b',' });
        }
    }
}

/// Totals of one group (all flights, one type, …).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Totals {
    pub flights: u64,
    pub points: u64,
    pub trip_fuel_kg: f64,
    pub co2_kg: f64,
    pub h2o_kg: f64,
    pub so2_kg: f64,
    pub distance_km: f64,
    pub duration_s: f64,
}

/// The inventory: totals over every computed flight, by modelled type, and what was
/// skipped and why.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Inventory {
    pub flights: u64,
    pub flights_computed: u64,
    pub rows: u64,
    pub total: Totals,
    pub by_type: BTreeMap<String, Totals>,
    /// Flights not computed, by status (`not_modelled`, `unknown_type`, `failed`).
    pub flights_skipped: BTreeMap<String, u64>,
    /// Designators not computed, with their flight counts.
    pub skipped_types: BTreeMap<String, u64>,
    pub emission_indices: EmissionIndices,
    pub threads: usize,
}

impl Inventory {
    fn add(&mut self, typecode: &str, r: &FlightResult) {
        self.flights += 1;
        self.rows += r.points as u64;
        let Some(s) = &r.flight else {
            *self
                .flights_skipped
                .entry(r.status.name().to_string())
                .or_insert(0) += 1;
            *self.skipped_types.entry(typecode.to_string()).or_insert(0) += 1;
            return;
        };
        self.flights_computed += 1;
        let kind = r.modelled_type.clone().unwrap_or_default();
        for t in [&mut self.total, self.by_type.entry(kind).or_default()] {
            t.flights += 1;
            t.points += r.points as u64;
            t.trip_fuel_kg += s.trip_fuel_kg;
            t.co2_kg += r.emissions.co2_kg;
            t.h2o_kg += r.emissions.h2o_kg;
            t.so2_kg += r.emissions.so2_kg;
            if r.distance_km.is_finite() {
                t.distance_km += r.distance_km;
            }
            t.duration_s += s.duration_s;
        }
    }

    fn to_table(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "Fleet inventory: {} flights ({} computed), {} rows, {} threads",
            self.flights, self.flights_computed, self.rows, self.threads
        );
        let _ = writeln!(
            s,
            "  {:<6} {:>8} {:>14} {:>14} {:>12}",
            "type", "flights", "fuel kg", "CO2 kg", "distance km"
        );
        let mut line = |name: &str, t: &Totals| {
            let _ = writeln!(
                s,
                "  {:<6} {:>8} {:>14.0} {:>14.0} {:>12.0}",
                name, t.flights, t.trip_fuel_kg, t.co2_kg, t.distance_km
            );
        };
        for (k, t) in &self.by_type {
            line(k, t);
        }
        line("total", &self.total);
        if !self.flights_skipped.is_empty() {
            let list: Vec<String> = self
                .flights_skipped
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect();
            let _ = writeln!(s, "  skipped flights: {}", list.join(", "));
            let types: Vec<String> = self
                .skipped_types
                .iter()
                .map(|(k, v)| format!("{} ({v})", if k.is_empty() { "none" } else { k }))
                .collect();
            let _ = writeln!(s, "  skipped types: {}", types.join(", "));
        }
        s
    }
}

/// The fleet options from the arguments; the errors name the option.
fn options(args: &Args) -> Result<FleetOptions, String> {
    let bad = |name: &str, v: f64, allowed: &str| {
        format!(
            "{name} = {} is invalid (allowed: {allowed})",
            MessageValue(v)
        )
    };
    let w = args.smoothing_s;
    if !(w.is_finite() && (0.0..=3600.0).contains(&w)) {
        return Err(bad("--smoothing-s", w, "0 to 3600 s"));
    }
    if !(args.silence_s.is_finite() && (60.0..=86_400.0).contains(&args.silence_s)) {
        return Err(bad("--silence-s", args.silence_s, "60 to 86400 s"));
    }
    let mass = match (args.initial_mass_fraction, &args.mass_column) {
        (Some(f), _) => {
            if !(f.is_finite() && (0.3..=1.5).contains(&f)) {
                return Err(bad("--initial-mass-fraction", f, "0.3 to 1.5 of MTOM"));
            }
            MassRule::FractionOfMtom(f)
        }
        (None, Some(_)) => MassRule::PerFlight {
            fallback_fraction: 0.8,
        },
        (None, None) => {
            let rule = MassEstimateRule {
                load_factor: args.load_factor,
                ..MassEstimateRule::default()
            };
            rule.validate().map_err(|e| e.to_string())?;
            MassRule::Estimate(rule)
        }
    };
    let emissions = EmissionIndices {
        co2_kg_per_kg: args.ei_co2,
        h2o_kg_per_kg: args.ei_h2o,
        so2_kg_per_kg: args.ei_so2,
    };
    emissions.validate().map_err(|e| e.to_string())?;
    Ok(FleetOptions {
        trajectory: TrajectoryOptions {
            model: args.options.options()?,
            smoothing_window_s: w,
            lto: args.lto,
            filter_envelope: args.filter_envelope,
            taxi_fuel: args.taxi_fuel,
        },
        mass,
        emissions,
    })
}

/// A time for the flights table: ISO 8601 UTC for Unix times after 1973, else seconds.
fn time_text(t: f64) -> String {
    if !t.is_finite() {
        return String::new();
    }
    if (1e8..1e11).contains(&t) {
        let ns = (t * 1e9).round() as i128;
        if let Ok(d) = time::OffsetDateTime::from_unix_timestamp_nanos(ns) {
            let fmt = time::format_description::well_known::Rfc3339;
            if let Ok(s) = d.format(&fmt) {
                return s;
            }
        }
    }
    csv_number(t)
}

/// The flights-table fields of one flight.
fn flight_fields(ids: &[String; 4], r: &FlightResult) -> Vec<String> {
    let s = r.flight.as_ref();
    let num = |x: Option<f64>| x.map_or(String::new(), csv_number);
    let reason = match &r.status {
        psmodel::fleet::FlightStatus::NotModelled(why)
        | psmodel::fleet::FlightStatus::Failed(why) => why.clone(),
        _ => String::new(),
    };
    vec![
        ids[0].clone(),
        r.flight_number.to_string(),
        ids[1].clone(),
        ids[2].clone(),
        ids[3].clone(),
        r.modelled_type.clone().unwrap_or_default(),
        r.type_resolution.to_string(),
        time_text(r.start_time_s),
        time_text(r.end_time_s),
        csv_number(r.end_time_s - r.start_time_s),
        csv_number(r.distance_km),
        csv_number(r.initial_mass_kg),
        r.mass_source.map_or("", |m| m.name()).to_string(),
        num(s.map(|s| s.trip_fuel_kg)),
        num(s.map(|_| r.emissions.co2_kg)),
        num(s.map(|_| r.emissions.h2o_kg)),
        num(s.map(|_| r.emissions.so2_kg)),
        r.points.to_string(),
        s.map_or(String::new(), |s| s.points_computed.to_string()),
        s.map_or(String::new(), |s| s.points_bridged.to_string()),
        r.status.name().to_string(),
        reason,
    ]
}

pub fn run(args: &Args) -> Result<(), String> {
    let db = args.database.load()?;
    let types = TypeTable::embedded();
    let masses = MassTable::embedded();
    if let Some(code) = &args.aircraft {
        db.get(code).map_err(|e| e.to_string())?;
    }
    let options = options(args)?;
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, 256);
    let data = FleetData {
        database: &db,
        types: &types,
        masses: &masses,
    };
    let progress = std::io::stderr().is_terminal();
    let writer = Writer {
        inventory: Inventory {
            threads,
            emission_indices: options.emissions,
            ..Inventory::default()
        },
        flights_out: match &args.output {
            Some(p) => Some(TableSink::create(p, &FLIGHT_COLUMNS)?),
            None => None,
        },
        points_out: match &args.points {
            Some(p) => Some(TableSink::create(p, &point_columns())?),
            None => None,
        },
        line: PointLine::default(),
        started: progress.then(Instant::now),
        last_report: Instant::now(),
    };
    let keep_points = args.points.is_some();
    let inventory = if threads == 1 {
        let mut serial = Serial {
            data: &data,
            options: &options,
            keep_points,
            writer,
            split: Split::default(),
            parsed: None,
            spare: None,
        };
        read_all(args, &mut serial)?;
        serial.writer.finish()?
    } else {
        pooled(args, threads, &data, &options, keep_points, writer)?
    };
    if progress {
        eprintln!();
    }
    if let Some(p) = &args.summary_json {
        let text = serde_json::to_string_pretty(&inventory).map_err(|e| e.to_string())?;
        std::fs::write(p, text + "\n").map_err(|e| format!("{}: {e}", p.display()))?;
    }
    let table = inventory.to_table();
    let to_stdout = args.output.as_ref().is_some_and(|p| p.as_os_str() == "-")
        || args.points.as_ref().is_some_and(|p| p.as_os_str() == "-");
    if to_stdout {
        eprint!("{table}");
    } else {
        print!("{table}");
    }
    Ok(())
}

/// Writes the flights' outcomes in the order it is given them, and adds them up.
struct Writer {
    inventory: Inventory,
    flights_out: Option<TableSink>,
    points_out: Option<TableSink>,
    line: PointLine,
    /// When the run started, if a progress line is shown.
    started: Option<Instant>,
    last_report: Instant,
}

impl Writer {
    fn write(&mut self, done: &Done) -> Result<(), String> {
        let werr = |e: String| format!("writing the output: {e}");
        for result in &done.results {
            self.inventory.add(&done.job_ids[3], result);
            if let Some(w) = self.flights_out.as_mut() {
                w.write_row(&flight_fields(&done.job_ids, result))
                    .map_err(werr)?;
            }
            if let Some(w) = self.points_out.as_mut() {
                for o in &result.outputs {
                    write_point(w, &mut self.line, &done.job_ids, o).map_err(werr)?;
                }
            }
        }
        if let Some(started) = self.started {
            if self.last_report.elapsed().as_millis() >= 500 {
                self.last_report = Instant::now();
                let i = &self.inventory;
                eprint!(
                    "\r{} flights, {} rows, {:.0} rows/s   ",
                    i.flights,
                    i.rows,
                    i.rows as f64 / started.elapsed().as_secs_f64()
                );
            }
        }
        Ok(())
    }

    fn finish(self) -> Result<Inventory, String> {
        for w in [self.flights_out, self.points_out].into_iter().flatten() {
            w.finish().map_err(|e| format!("writing the output: {e}"))?;
        }
        Ok(self.inventory)
    }
}

/// Everything on the calling thread (`--threads 1`): each block parsed when read, each
/// finished flight run and written at once.
struct Serial<'d> {
    data: &'d FleetData<'d>,
    options: &'d FleetOptions,
    keep_points: bool,
    writer: Writer,
    split: Split,
    /// The block parsed and not yet taken.
    parsed: Option<Parsed>,
    spare: Option<Spare>,
}

impl Exec for Serial<'_> {
    fn inline(&self) -> bool {
        true
    }

    fn parse(&mut self, layout: &Arc<Layout>, mut parsed: Parsed) -> Result<(), String> {
        parsed.parse_block(layout, &mut self.split);
        self.parsed = Some(parsed);
        Ok(())
    }

    fn parsing(&self) -> usize {
        usize::from(self.parsed.is_some())
    }

    fn capacity(&self) -> usize {
        1
    }

    fn next_parsed(&mut self) -> Result<Parsed, String> {
        self.parsed
            .take()
            .ok_or_else(|| "internal error: no block parsed".to_string())
    }

    fn run(&mut self, job: Job) -> Result<(), String> {
        let results = run_flight(self.data, self.options, &job.input, self.keep_points);
        let (done, spare) = job.done(results);
        self.spare = Some(spare);
        self.writer.write(&done)
    }

    fn spare(&mut self) -> Option<Spare> {
        self.spare.take()
    }
}

/// Work for the pool's workers.
enum Work {
    /// A block of plain lines to parse: its place in the order of blocks.
    Parse(u64, Arc<Layout>, Parsed),
    Flight(Job),
}

/// Blocks being parsed at once, and flights waiting to run, per worker: enough that a
/// worker finds work waiting while the calling thread gathers rows or waits for the
/// processor (on a busy machine it may lose it for a few milliseconds at a time: 8
/// blocks are about 3 ms of parsing).
const BLOCKS_IN_FLIGHT_PER_WORKER: usize = 8;
const FLIGHTS_WAITING_PER_WORKER: usize = 4;

/// The calling thread's side of the pool: it reads the blocks and hands them out,
/// gathers the parsed rows in the order of the blocks and hands the finished flights
/// out; the workers parse blocks and run flights; a writing thread puts the outcomes
/// back into the order the flights finished in.
struct Pool {
    work: mpsc::SyncSender<Work>,
    parsed: mpsc::Receiver<(u64, std::thread::Result<Parsed>)>,
    spare: mpsc::Receiver<Spare>,
    /// Blocks parsed before an earlier one, by place.
    early: BTreeMap<u64, Parsed>,
    /// The next block's place, and the next one to take back.
    sent: u64,
    taken: u64,
    capacity: usize,
}

impl Exec for Pool {
    fn inline(&self) -> bool {
        false
    }

    fn parse(&mut self, layout: &Arc<Layout>, parsed: Parsed) -> Result<(), String> {
        let work = Work::Parse(self.sent, Arc::clone(layout), parsed);
        self.work.send(work).map_err(|_| stopped())?;
        self.sent += 1;
        Ok(())
    }

    fn parsing(&self) -> usize {
        (self.sent - self.taken) as usize
    }

    fn capacity(&self) -> usize {
        self.capacity
    }

    fn next_parsed(&mut self) -> Result<Parsed, String> {
        let next = self.taken;
        let parsed = loop {
            if let Some(p) = self.early.remove(&next) {
                break p;
            }
            let (k, parsed) = self.parsed.recv().map_err(|_| stopped())?;
            // A panic in a worker is a bug: carried on to the calling thread.
            let parsed = parsed.unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            self.early.insert(k, parsed);
        };
        self.taken += 1;
        Ok(parsed)
    }

    fn run(&mut self, job: Job) -> Result<(), String> {
        self.work.send(Work::Flight(job)).map_err(|_| stopped())
    }

    fn spare(&mut self) -> Option<Spare> {
        self.spare.try_recv().ok()
    }
}

fn stopped() -> String {
    "internal error: the workers stopped".to_string()
}

/// `read_all` on `threads` workers (see `Pool`).
fn pooled(
    args: &Args,
    threads: usize,
    data: &FleetData,
    options: &FleetOptions,
    keep_points: bool,
    mut writer: Writer,
) -> Result<Inventory, String> {
    let capacity = BLOCKS_IN_FLIGHT_PER_WORKER * threads;
    let (work_tx, work_rx) =
        mpsc::sync_channel::<Work>(capacity + FLIGHTS_WAITING_PER_WORKER * threads);
    // Held by the workers alone: once they have all stopped (the writer failed), handing
    // out more work fails instead of waiting.
    let work_rx = Arc::new(Mutex::new(work_rx));
    std::thread::scope(|scope| -> Result<Inventory, String> {
        let (parsed_tx, parsed_rx) = mpsc::channel();
        let (done_tx, done_rx) = mpsc::channel::<(u64, Done)>();
        // The vectors of finished flights, emptied, go back to the reader for new ones
        // (a few dozen at most: the rest are dropped).
        let (spare_tx, spare_rx) = mpsc::sync_channel::<Spare>(64);
        for _ in 0..threads {
            let (work_rx, parsed_tx, done_tx) =
                (Arc::clone(&work_rx), parsed_tx.clone(), done_tx.clone());
            let spare_tx = spare_tx.clone();
            scope.spawn(move || {
                let mut split = Split::default();
                loop {
                    let work = match work_rx.lock() {
                        Ok(rx) => rx.recv(),
                        Err(_) => return,
                    };
                    match work {
                        Err(_) => return,
                        Ok(Work::Parse(k, layout, mut parsed)) => {
                            let parsed = std::panic::catch_unwind(AssertUnwindSafe(|| {
                                parsed.parse_block(&layout, &mut split);
                                parsed
                            }));
                            let failed = parsed.is_err();
                            if parsed_tx.send((k, parsed)).is_err() || failed {
                                return;
                            }
                        }
                        Ok(Work::Flight(job)) => {
                            let results = run_flight(data, options, &job.input, keep_points);
                            let seq = job.seq;
                            let (done, spare) = job.done(results);
                            let _ = spare_tx.try_send(spare);
                            if done_tx.send((seq, done)).is_err() {
                                return;
                            }
                        }
                    }
                }
            });
        }
        drop((parsed_tx, done_tx, spare_tx, work_rx));
        // Writes the outcomes in flight order as they come.
        let writing = scope.spawn(move || -> Result<Inventory, String> {
            let mut waiting: BTreeMap<u64, Done> = BTreeMap::new();
            let mut next = 0u64;
            for (seq, done) in done_rx {
                waiting.insert(seq, done);
                while let Some(done) = waiting.remove(&next) {
                    next += 1;
                    writer.write(&done)?;
                }
            }
            writer.finish()
        });
        let mut pool = Pool {
            work: work_tx,
            parsed: parsed_rx,
            spare: spare_rx,
            early: BTreeMap::new(),
            sent: 0,
            taken: 0,
            capacity,
        };
        let read = read_all(args, &mut pool);
        // The workers stop once the work is done.
        drop(pool);
        let inventory = writing
            .join()
            .map_err(|_| "internal error: the writing thread panicked".to_string())??;
        read?;
        Ok(inventory)
    })
}
