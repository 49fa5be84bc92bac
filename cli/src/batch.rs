//! `psmodel batch`: one output row per input row, in order, each with its status.
//!
//! The file is streamed: memory does not grow with its length. A row that cannot be
//! evaluated keeps its input columns, gets empty numeric fields and the reason in
//! `status`.

use super::common::{csv_number, DatabaseArgs, OptionArgs};
use psmodel::csv_rows::{cell_number, CsvRows};
use psmodel::{evaluate, AirTemperature, AircraftDatabase, FlightState, ModelOptions, PointResult};
use std::io::{Read, Write};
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
    "overall_efficiency",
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
    let counts = process(&db, &options, input, output)?;
    eprintln!(
        "psmodel batch: {} rows, {} ok, {} with errors",
        counts.0,
        counts.1,
        counts.0 - counts.1
    );
    Ok(())
}

/// Streams `input` to `output`; returns (rows, rows ok).
pub fn process(
    db: &AircraftDatabase,
    options: &ModelOptions,
    input: impl Read,
    output: impl Write,
) -> Result<(usize, usize), String> {
    // Bounded rows: a huge or stray-quoted row is a row error or a warning, never an
    // abort or memory grown to the longest row.
    let mut reader = CsvRows::new(std::io::BufReader::new(input)).trim(true);
    let read_error = |e: std::io::Error| format!("reading the input: {e}");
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
    for name in REQUIRED {
        if !headers.iter().any(|h| h == name) {
            return Err(format!("input is missing the required column '{name}'"));
        }
    }
    let index = |name: &str| headers.iter().position(|h| h == name);
    let columns = Columns {
        aircraft: index("aircraft").unwrap_or(0),
        mass: index("mass_kg").unwrap_or(0),
        mach: index("mach").unwrap_or(0),
        flight_level: index("flight_level").unwrap_or(0),
        temperature: index("air_temperature_k"),
        climb: index("rate_of_climb_m_s"),
        tas_rate: index("tas_rate_m_s2"),
        latitude: index("latitude_deg"),
    };
    let mut writer = csv::WriterBuilder::new().flexible(true).from_writer(output);
    let mut out_header: Vec<&str> = headers.iter().collect();
    out_header.extend(OUTPUT_COLUMNS);
    writer
        .write_record(&out_header)
        .map_err(|e| e.to_string())?;
    let (mut rows, mut ok) = (0, 0);
    let width = headers.len();
    let mut record = csv::StringRecord::new();
    while let Some(read) = reader.next_text_row(&mut record).map_err(read_error)? {
        rows += 1;
        if let Some(warning) = read.as_ref().ok().and_then(|span| span.quote_warning()) {
            eprintln!("psmodel batch: warning: row {rows}: {warning}");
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
                    columns.state(r).and_then(|(code, state)| {
                        let ac = db.get(&code).map_err(|e| e.to_string())?;
                        evaluate(ac, &state, options).map_err(|e| e.to_string())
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
                ok += 1;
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
    }
    writer.flush().map_err(|e| e.to_string())?;
    Ok((rows, ok))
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

impl Columns {
    fn state(&self, r: &csv::StringRecord) -> Result<(String, FlightState), String> {
        let required = |i: usize, name: &str| -> Result<f64, String> {
            let s = r.get(i).unwrap_or("");
            if s.is_empty() {
                return Err(format!("{name} is empty"));
            }
            cell_number(name, s)
        };
        let optional = |i: Option<usize>, name: &str| -> Result<Option<f64>, String> {
            match i.and_then(|i| r.get(i)).unwrap_or("") {
                "" => Ok(None),
                s => cell_number(name, s).map(Some),
            }
        };
        let code = r.get(self.aircraft).unwrap_or("").to_string();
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
