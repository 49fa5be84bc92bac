//! `psmodel fleet`: a fuel and emissions inventory of many flights in one run.
//!
//! A thin adapter over `psmodel::fleet`: the reading thread parses the rows of every
//! file, puts them together into flights (`FlightAssembler`) and hands each finished
//! flight to a pool of workers (`run_flight`); a writing thread puts the results back
//! into the order the flights finished in (the same for any number of threads) and
//! writes the flights table, the points and the inventory.

use super::common::{csv_number, write_csv_field, DatabaseArgs, OptionArgs};
use super::flight::{output_fields, output_numbers, OUTPUT_COLUMNS};
use super::number::write_f64;
use super::table_input::Table;
use super::table_output::{Kind, TableSink};
use psmodel::decimal::parse_cell_or_nan;
use psmodel::error::MessageValue;
use psmodel::fleet::assemble::{DEFAULT_MAX_ROWS_BEHIND, DEFAULT_SILENCE_S};
use psmodel::fleet::{
    run_flight, AssembledFlight, EmissionIndices, FleetData, FleetOptions, FlightAssembler,
    FlightInput, FlightResult, MassEstimateRule, MassRule, MassTable, TypeTable,
};
use psmodel::trajectory::{ColumnMap, PointOutput, Sample, TrajectoryOptions};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::Instant;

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

/// Where the identifying columns of a file are.
struct IdColumns {
    key: Vec<usize>,
    flight_id: Option<usize>,
    icao24: Option<usize>,
    callsign: Option<usize>,
    typecode: Option<usize>,
    mass: Option<usize>,
    longitude: Option<usize>,
}

/// The rows of a flight as they are read, in the form the flight runs from (handed
/// over without a copy), with the first non-empty identifiers and mass seen.
#[derive(Default)]
struct Gathered {
    samples: Vec<Sample>,
    longitude_deg: Vec<f64>,
    mass_kg: Option<f64>,
    /// The first non-empty flight_id, icao24, callsign and type designator.
    ids: [String; 4],
}

/// The emptied vectors of a flight that has run, for a new flight.
struct Spare {
    samples: Vec<Sample>,
    longitude_deg: Vec<f64>,
}

/// A flight ready to run, with what the flights table repeats of its input.
struct Job {
    seq: u64,
    flight_id: String,
    icao24: String,
    callsign: String,
    input: FlightInput,
}

/// A record's outcomes (one per flight in it), with their identification.
struct Done {
    job_ids: [String; 4],
    results: Vec<FlightResult>,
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
    let keep_points = args.points.is_some();
    let mut flights_out = match &args.output {
        Some(p) => Some(TableSink::create(p, &FLIGHT_COLUMNS)?),
        None => None,
    };
    let mut points_out = match &args.points {
        Some(p) => Some(TableSink::create(p, &point_columns())?),
        None => None,
    };
    let werr = |e: String| format!("writing the output: {e}");
    let progress = std::io::stderr().is_terminal();
    let started = Instant::now();

    let inventory = std::thread::scope(|scope| -> Result<Inventory, String> {
        let (job_tx, job_rx) = mpsc::sync_channel::<Job>(2 * threads);
        let job_rx = Arc::new(Mutex::new(job_rx));
        let (done_tx, done_rx) = mpsc::channel::<(u64, Done)>();
        // The vectors of finished flights, emptied, go back to the reader for new ones
        // (a few dozen at most: the rest are dropped).
        let (spare_tx, spare_rx) = mpsc::sync_channel::<Spare>(64);
        for _ in 0..threads {
            let (rx, tx) = (Arc::clone(&job_rx), done_tx.clone());
            let spare_tx = spare_tx.clone();
            let (data, options) = (&data, &options);
            scope.spawn(move || loop {
                let job = match rx.lock() {
                    Ok(guard) => guard.recv(),
                    Err(_) => return,
                };
                let Ok(job) = job else { return };
                let results = run_flight(data, options, &job.input, keep_points);
                let FlightInput {
                    designator,
                    mut samples,
                    mut longitude_deg,
                    ..
                } = job.input;
                samples.clear();
                longitude_deg.clear();
                let _ = spare_tx.try_send(Spare {
                    samples,
                    longitude_deg,
                });
                let ids = [job.flight_id, job.icao24, job.callsign, designator];
                if tx
                    .send((
                        job.seq,
                        Done {
                            job_ids: ids,
                            results,
                        },
                    ))
                    .is_err()
                {
                    return;
                }
            });
        }
        drop(done_tx);
        // Writes the results in flight order as they come.
        let writer = scope.spawn(move || -> Result<Inventory, String> {
            let mut inventory = Inventory {
                threads,
                emission_indices: options.emissions,
                ..Inventory::default()
            };
            let mut waiting: BTreeMap<u64, Done> = BTreeMap::new();
            let mut line = PointLine::default();
            let mut next = 0u64;
            let mut last_report = Instant::now();
            for (seq, done) in done_rx {
                waiting.insert(seq, done);
                while let Some(done) = waiting.remove(&next) {
                    next += 1;
                    for result in &done.results {
                        inventory.add(&done.job_ids[3], result);
                        if let Some(w) = flights_out.as_mut() {
                            w.write_row(&flight_fields(&done.job_ids, result))
                                .map_err(werr)?;
                        }
                        if let Some(w) = points_out.as_mut() {
                            for o in &result.outputs {
                                write_point(w, &mut line, &done.job_ids, o).map_err(werr)?;
                            }
                        }
                    }
                    if progress && last_report.elapsed().as_millis() >= 500 {
                        last_report = Instant::now();
                        let secs = started.elapsed().as_secs_f64();
                        eprint!(
                            "\r{} flights, {} rows, {:.0} rows/s   ",
                            inventory.flights,
                            inventory.rows,
                            inventory.rows as f64 / secs
                        );
                    }
                }
            }
            for w in [flights_out, points_out].into_iter().flatten() {
                w.finish().map_err(werr)?;
            }
            Ok(inventory)
        });
        drop(spare_tx);
        let read = read_all(args, &job_tx, &spare_rx);
        drop(job_tx);
        let inventory = writer
            .join()
            .map_err(|_| "internal error: the writing thread panicked".to_string())??;
        read?;
        Ok(inventory)
    })?;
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

/// Reads every file, assembles the flights and sends each finished one to the workers.
/// Per row: one hash look-up of the flight's key, the sample parsed into its flight's
/// vector, the identifiers copied only while the flight has none (no allocation once
/// the vectors of the flights in progress have grown).
fn read_all(
    args: &Args,
    jobs: &mpsc::SyncSender<Job>,
    spare: &mpsc::Receiver<Spare>,
) -> Result<(), String> {
    let mut assembler: FlightAssembler<Gathered> =
        FlightAssembler::new(args.silence_s, DEFAULT_MAX_ROWS_BEHIND);
    let default_type = args.aircraft.as_deref().unwrap_or("");
    let mut finished = Vec::new();
    let mut seq = 0u64;
    let mut key = String::new();
    let mut send = |finished: &mut Vec<AssembledFlight<Gathered>>| -> Result<(), String> {
        for f in finished.drain(..) {
            let job = job(seq, &f.key, f.rows, default_type);
            seq += 1;
            jobs.send(job)
                .map_err(|_| "internal error: the workers stopped".to_string())?;
        }
        Ok(())
    };
    for path in &args.inputs {
        let (mut table, header) = Table::open(path)?;
        let refs: Vec<&str> = header.iter().map(String::as_str).collect();
        let map = ColumnMap::from_header(&refs).map_err(|e| format!("{}: {e}", path.display()))?;
        let ids = IdColumns::from_header(&header, args)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let id_columns = [ids.flight_id, ids.icao24, ids.callsign, ids.typecode];
        loop {
            let more = table
                .next_row(|cells| {
                    let cell = |i: usize| cells.get(i);
                    key.clear();
                    for (n, &i) in ids.key.iter().enumerate() {
                        if n > 0 {
                            key.push('\u{1f}');
                        }
                        key.push_str(trimmed(cell(i).unwrap_or("")));
                    }
                    let text = |c: Option<usize>| c.and_then(cell).map_or("", trimmed);
                    let num =
                        |c: Option<usize>| c.and_then(cell).map_or(f64::NAN, parse_cell_or_nan);
                    let sample = map.parse_row(cell);
                    let add = |g: &mut Gathered| {
                        if g.samples.capacity() == 0 {
                            if let Ok(s) = spare.try_recv() {
                                (g.samples, g.longitude_deg) = (s.samples, s.longitude_deg);
                            }
                        }
                        g.samples.push(sample);
                        g.longitude_deg.push(num(ids.longitude));
                        if g.mass_kg.is_none() && ids.mass.is_some() {
                            g.mass_kg = Some(num(ids.mass)).filter(|m| m.is_finite());
                        }
                        for (kept, &column) in g.ids.iter_mut().zip(&id_columns) {
                            if kept.is_empty() {
                                kept.push_str(text(column));
                            }
                        }
                    };
                    assembler.push(&key, sample.time_s, add, &mut finished);
                })
                .map_err(|e| format!("{}: {e}", path.display()))?;
            if !more {
                break;
            }
            if !finished.is_empty() {
                send(&mut finished)?;
            }
        }
    }
    finished.extend(assembler.finish());
    send(&mut finished)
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
