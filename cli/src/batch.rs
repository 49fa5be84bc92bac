//! `psmodel batch`: one output row per input row, in order, each with its status.
//!
//! The file is streamed: memory does not grow with its length. A row that cannot be
//! evaluated keeps its input columns, gets empty numeric fields and the reason in
//! `status`.

use super::common::{csv_number, DatabaseArgs, OptionArgs};

mod fast;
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
///
/// Plain lines (no quotes, no lone carriage return, valid UTF-8) are read in blocks of
/// about a mebibyte without the CSV reader, evaluated through the batch kernel and
/// written with a shortest-round-trip formatter, on every core for a large input; from
/// the first block that is not plain on, the CSV reader takes over (positions in its
/// messages continued), so the output is the same bytes either way.
pub fn process(
    db: &AircraftDatabase,
    options: &ModelOptions,
    input: impl Read,
    output: impl Write,
) -> Result<(usize, usize), String> {
    fast::process(db, options, input, output)
}

/// `process` with the CSV reader for every row (the reference the fast path is tested
/// against).
#[cfg(test)]
pub fn process_records(
    db: &AircraftDatabase,
    options: &ModelOptions,
    input: impl Read,
    output: impl Write,
) -> Result<(usize, usize), String> {
    process_from(db, options, input, output, None)
}

/// `process_records`, optionally continuing after a header and `position` (the
/// header bytes are in `input`; see `fast::process`).
fn process_from<R: Read>(
    db: &AircraftDatabase,
    options: &ModelOptions,
    input: R,
    output: impl Write,
    resume: Option<(csv::Position, usize, usize)>,
) -> Result<(usize, usize), String> {
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(fast::NoSeek(input));
    let headers = reader
        .headers()
        .map_err(|e| format!("input header: {e}"))?
        .clone();
    let columns = Columns::of(&headers)?;
    let mut writer = csv::WriterBuilder::new().flexible(true).from_writer(output);
    let (mut rows, mut ok) = match resume {
        None => {
            let mut out_header: Vec<&str> = headers.iter().collect();
            out_header.extend(OUTPUT_COLUMNS);
            writer
                .write_record(&out_header)
                .map_err(|e| e.to_string())?;
            (0, 0)
        }
        Some((position, rows, ok)) => {
            // The header line is read again (above); go on where the fast path stopped.
            reader
                .seek_raw(std::io::SeekFrom::Current(0), position)
                .map_err(|e| format!("input: {e}"))?;
            (rows, ok)
        }
    };
    let width = headers.len();
    for record in reader.records() {
        rows += 1;
        let (fields, outcome): (Vec<String>, Result<PointResult, String>) = match record {
            Ok(r) => {
                let mut fields: Vec<String> = r.iter().map(str::to_string).collect();
                let outcome = if fields.len() != width {
                    Err(format!(
                        "row has {} fields, header has {width}",
                        fields.len()
                    ))
                } else {
                    columns.state(&r).and_then(|(code, state)| {
                        let ac = db.get(&code).map_err(|e| e.to_string())?;
                        evaluate(ac, &state, options).map_err(|e| e.to_string())
                    })
                };
                fields.resize(width, String::new());
                (fields, outcome)
            }
            Err(e) => (
                vec![String::new(); width],
                Err(format!("unreadable row: {e}")),
            ),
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
            .map(|(code, s)| (code.to_string(), s))
    }

    /// The aircraft code and state of a row whose field `i` is `get(i)`.
    fn state_of<'a>(
        &self,
        get: impl Fn(usize) -> Option<&'a str>,
    ) -> Result<(&'a str, FlightState), String> {
        let r = &get;
        let required = |i: usize, name: &str| -> Result<f64, String> {
            let s = r(i).unwrap_or("");
            if s.is_empty() {
                return Err(format!("{name} is empty"));
            }
            s.parse::<f64>()
                .map_err(|_| format!("{name} = '{s}' is not a number"))
        };
        let optional = |i: Option<usize>, name: &str| -> Result<Option<f64>, String> {
            match i.and_then(r).unwrap_or("") {
                "" => Ok(None),
                s => s
                    .parse::<f64>()
                    .map(Some)
                    .map_err(|_| format!("{name} = '{s}' is not a number")),
            }
        };
        let code = r(self.aircraft).unwrap_or("");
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

    /// `process` (fast path, then the CSV reader from the first block that is not
    /// plain) against `process_records` (the CSV reader throughout).
    fn same_bytes(input: &[u8]) {
        let db = AircraftDatabase::embedded();
        let options = ModelOptions::default();
        let (mut fast, mut slow) = (Vec::new(), Vec::new());
        let a = process(db, &options, input, &mut fast);
        let b = process_records(db, &options, input, &mut slow);
        assert_eq!(a, b);
        assert!(fast == slow, "outputs differ");
    }

    fn rows(n: usize, salt: usize) -> String {
        let mut s = String::new();
        for i in 0..n {
            let x = ((i * 7919 + salt) % 1000) as f64 / 1000.0;
            match i % 97 {
                0 => s.push_str("A320,abc,0.7,300\n"),
                1 => s.push('\n'),
                2 => s.push_str(" B738 , 60000 , 0.7 ,  310 ,\r\n"),
                3 => s.push_str("A320,60000\n"),
                4 => s.push_str("XXXX,60000,0.7,300\n"),
                5 => s.push_str("A320,1e7,0.7,300\n"),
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

    #[test]
    fn the_fast_path_writes_the_csv_readers_bytes() {
        let header = "aircraft,mass_kg,mach,flight_level\n";
        // Plain throughout, over several blocks (two rounds of two blocks).
        let plain = format!("{header}{}", rows(200_000, 1));
        assert!(plain.len() > 3 * fast::BLOCK_BYTES);
        same_bytes(plain.as_bytes());
        // A quoted field, then invalid UTF-8, in the third block: the CSV reader takes
        // over there (its messages name positions counted from the start).
        let mut late = format!("{header}{}", rows(120_000, 2)).into_bytes();
        late.extend_from_slice(b"\"A320\",\"60000\",0.7,300\nA320,6\xff0000,0.7,300\n");
        late.extend_from_slice(rows(1_000, 3).as_bytes());
        same_bytes(&late);
        let mut bad_utf8 = format!("{header}{}", rows(120_000, 4)).into_bytes();
        bad_utf8.extend_from_slice(b"A320,6\xff0000,0.7,300\nA320\r60000,0.7,300\n");
        bad_utf8.extend_from_slice(rows(1_000, 5).as_bytes());
        same_bytes(&bad_utf8);
        // Special headers go to the CSV reader whole; small inputs.
        for input in [
            "",
            "\n",
            header,
            "\u{feff}aircraft,mass_kg,mach,flight_level\nA320,60000,0.7,300\n",
            "\"aircraft\",mass_kg,mach,flight_level\nA320,60000,0.7,300",
            "aircraft,mass_kg,mach\nA320,60000,0.7\n",
        ] {
            same_bytes(input.as_bytes());
        }
    }
}
