//! `psmodel flight`: fuel, thrust and efficiency along a recorded or planned trajectory.
//!
//! A thin adapter: reads the CSV, hands each row to `psmodel::trajectory`, writes each
//! result next to its input columns as soon as it is ready (memory does not grow with
//! the file), and prints the summary.

use super::common::{csv_number, DatabaseArgs, OptionArgs};
use psmodel::trajectory::synthetic::SAMPLE_INITIAL_MASS_KG;
use psmodel::trajectory::{ColumnMap, FlightProcessor, PointOutput, Summary, TrajectoryOptions};
use std::io::{Read, Write};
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
    /// Initial (take-off) mass, kg: the mass at the first row.
    #[arg(long, conflicts_with = "initial_mass_fraction")]
    pub initial_mass_kg: Option<f64>,
    /// Initial mass as a fraction of the maximum take-off mass (Eq. 49).
    #[arg(long)]
    pub initial_mass_fraction: Option<f64>,
    /// Below FL 30 use the Section 8 (ICAO LTO) fuel flows, and add the parts of the LTO
    /// cycle missing from the record with the ICAO times.
    #[arg(long)]
    pub lto: bool,
    /// Exclude points outside the operating envelope (footnote 12's relaxed limits) from
    /// the fuel integration, bridging them.
    #[arg(long)]
    pub filter_envelope: bool,
    /// Width of the centred local-regression window for the derivatives (dFL/dt, dV/dt,
    /// dV_w/dt), s.
    #[arg(long, default_value_t = psmodel::trajectory::DEFAULT_SMOOTHING_WINDOW_S)]
    pub smoothing_s: f64,
    /// Burn the ICAO idle fuel flow on the ground (taxi); default: no fuel on the ground.
    #[arg(long)]
    pub taxi_fuel: bool,
    /// Write every input row with the results appended.
    #[arg(short, long, value_name = "CSV")]
    pub output: Option<PathBuf>,
    /// Write the summary as JSON.
    #[arg(long, value_name = "FILE")]
    pub summary_json: Option<PathBuf>,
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
  time:        time_s (s) | timestamp (ISO 8601, e.g. 2024-05-14T06:00:00Z, or Unix s)
  altitude:    flight_level | pressure_altitude_ft | pressure_altitude_m
  speed:       mach | true_airspeed_m_s | true_airspeed_kt | calibrated_airspeed_kt |
               groundspeed_kt (needs track_deg; with the wind, Eq. 14)
  optional:    air_temperature_k | isa_deviation_k (default ISA);
               rate_of_climb_m_s (true) | vertical_rate_ft_min (pressure altitude rate,
               Eq. 15) (default: derived from the altitude series);
               wind_speed_m_s + wind_direction_deg (from) | wind_u_m_s + wind_v_m_s;
               latitude_deg (local gravity, Eotvos); heading_deg; track_deg
  When a group has several columns, the first in the order above is used.
Output columns (after the input columns):
  mach, true_airspeed_m_s, rate_of_climb_m_s, lift_coefficient, drag_coefficient,
  lift_to_drag, thrust_n, overall_efficiency (in service, Eq. 66), fuel_flow_kg_s,
  mass_kg, fuel_burned_kg (cumulative), phase, limits, status
See docs/flight.md for the statuses, the phases and the smoothing.";

/// Output columns appended after the input columns.
pub const OUTPUT_COLUMNS: [&str; 14] = [
    "mach",
    "true_airspeed_m_s",
    "rate_of_climb_m_s",
    "lift_coefficient",
    "drag_coefficient",
    "lift_to_drag",
    "thrust_n",
    "overall_efficiency",
    "fuel_flow_kg_s",
    "mass_kg",
    "fuel_burned_kg",
    "phase",
    "limits",
    "status",
];

/// The output values of one point, in `OUTPUT_COLUMNS` order.
pub fn output_fields(o: &PointOutput) -> [String; 14] {
    [
        csv_number(o.mach),
        csv_number(o.true_airspeed_m_s),
        csv_number(o.rate_of_climb_m_s),
        csv_number(o.lift_coefficient),
        csv_number(o.drag_coefficient),
        csv_number(o.lift_to_drag),
        csv_number(o.thrust_n),
        csv_number(o.overall_efficiency),
        csv_number(o.fuel_flow_kg_s),
        csv_number(o.mass_kg),
        csv_number(o.fuel_burned_kg),
        o.phase.to_string(),
        o.limits.to_string(),
        o.status.to_string(),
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
    let initial_mass_kg = match (args.initial_mass_kg, args.initial_mass_fraction) {
        (Some(m), _) => m,
        (None, Some(f)) => {
            if !(f.is_finite() && f > 0.0 && f <= 1.2) {
                return Err(format!("--initial-mass-fraction = {f} is invalid (allowed: 0 < fraction <= 1.2 of MTOM)"));
            }
            f * aircraft.mtom_kg
        }
        (None, None) if sample => SAMPLE_INITIAL_MASS_KG,
        (None, None) => return Err("give --initial-mass-kg or --initial-mass-fraction".into()),
    };
    let options = TrajectoryOptions {
        model: args.options.options()?,
        smoothing_window_s: args.smoothing_s,
        lto: args.lto,
        filter_envelope: args.filter_envelope,
        taxi_fuel: args.taxi_fuel,
    };
    let input: Box<dyn Read> = match &args.trajectory {
        None => Box::new(SAMPLE_FLIGHT_CSV.as_bytes()),
        Some(p) if p.as_os_str() == "-" => Box::new(std::io::stdin()),
        Some(p) => Box::new(std::fs::File::open(p).map_err(|e| format!("{}: {e}", p.display()))?),
    };
    let output: Option<Box<dyn Write>> = match &args.output {
        Some(p) => Some(Box::new(std::io::BufWriter::new(
            std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?,
        ))),
        None => None,
    };
    let mut plot = args
        .plot
        .as_ref()
        .map(|_| super::plot::ProfileSeries::default());
    let summary = process(aircraft, initial_mass_kg, options, input, output, |o| {
        if let Some(p) = plot.as_mut() {
            p.push(o);
        }
    })?;
    print!("{}", summary.to_table());
    if let Some(p) = &args.summary_json {
        let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
        std::fs::write(p, text + "\n").map_err(|e| format!("{}: {e}", p.display()))?;
    }
    if let (Some(path), Some(series)) = (&args.plot, &plot) {
        super::plot::draw_profile(path, series, &summary)?;
    }
    Ok(())
}

/// Streams `input` through the trajectory processor into `output` (if any); `each`
/// sees every result in order. Returns the summary. Fails only on a whole-file problem
/// (unreadable file, unusable header); bad rows get a status.
pub fn process(
    aircraft: &psmodel::Aircraft,
    initial_mass_kg: f64,
    options: TrajectoryOptions,
    input: impl Read,
    output: Option<impl Write>,
    mut each: impl FnMut(&PointOutput),
) -> Result<Summary, String> {
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(input);
    let headers = reader
        .headers()
        .map_err(|e| format!("reading the header: {e}"))?
        .clone();
    let names: Vec<&str> = headers.iter().collect();
    let map = ColumnMap::from_header(&names).map_err(|e| e.to_string())?;
    for note in &map.notes {
        eprintln!("psmodel flight: {note}");
    }
    let width = names.len();
    let mut writer = output.map(|w| csv::WriterBuilder::new().flexible(true).from_writer(w));
    if let Some(w) = writer.as_mut() {
        let mut header: Vec<&str> = names.clone();
        header.extend_from_slice(&OUTPUT_COLUMNS);
        w.write_record(&header).map_err(|e| e.to_string())?;
    }
    let mut processor: FlightProcessor<csv::StringRecord> =
        FlightProcessor::new(aircraft, initial_mass_kg, options).map_err(|e| e.to_string())?;
    let mut write_ready = |p: &mut FlightProcessor<csv::StringRecord>| -> Result<(), String> {
        while let Some((o, record)) = p.next_output() {
            each(&o);
            if let Some(w) = writer.as_mut() {
                // Input columns as read (padded to the header's width), then the results.
                let mut row: Vec<String> = (0..width)
                    .map(|i| record.get(i).unwrap_or("").to_string())
                    .collect();
                row.extend(output_fields(&o));
                w.write_record(&row).map_err(|e| e.to_string())?;
            }
        }
        Ok(())
    };
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        // A row the CSV reader cannot decode (e.g. invalid UTF-8) is kept as an empty row
        // so that it still gets a status.
        let record = record.unwrap_or_else(|e| {
            eprintln!("psmodel flight: line {line}: {e}");
            csv::StringRecord::new()
        });
        let sample = map.parse_row(|i| record.get(i));
        processor.push(sample, record);
        write_ready(&mut processor)?;
    }
    processor.finish();
    write_ready(&mut processor)?;
    if let Some(mut w) = writer {
        w.flush().map_err(|e| e.to_string())?;
    }
    Ok(processor.summary().clone())
}
