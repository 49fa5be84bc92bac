//! Helpers shared by the subcommands: the database, the model options, number output.

use psmodel::{AircraftDatabase, ModelOptions};
use std::borrow::Cow;
use std::path::PathBuf;

/// Where the aircraft data comes from.
#[derive(clap::Args, Debug, Clone)]
pub struct DatabaseArgs {
    /// Aircraft CSV with the columns of data/aircraft.csv (default: the embedded 67 types).
    #[arg(long, value_name = "CSV")]
    pub aircraft_file: Option<PathBuf>,
}

impl DatabaseArgs {
    pub fn load(&self) -> Result<Cow<'static, AircraftDatabase>, String> {
        match &self.aircraft_file {
            None => Ok(Cow::Borrowed(AircraftDatabase::embedded())),
            Some(p) => AircraftDatabase::from_csv_path(p)
                .map(Cow::Owned)
                .map_err(|e| e.to_string()),
        }
    }
}

/// The model options of `psmodel::ModelOptions`, as flags.
#[derive(clap::Args, Debug, Clone)]
pub struct OptionArgs {
    /// In-service multiplier on the overall efficiency, Eq. (66).
    #[arg(long, default_value_t = psmodel::constants::DEFAULT_DETERIORATION_FACTOR, allow_negative_numbers = true)]
    pub deterioration_factor: f64,
    /// Lower calorific value of the fuel, J/kg (Jet A-1: 43.13e6).
    #[arg(long, default_value_t = psmodel::constants::LCV_JET_A1_J_KG, allow_negative_numbers = true)]
    pub lcv_j_kg: f64,
    /// Do not raise the fuel flow to flight idle in descent (Section 7).
    #[arg(long)]
    pub no_idle_floor: bool,
    /// Use the constant ISA gravity even where a latitude is given.
    #[arg(long)]
    pub constant_gravity: bool,
}

impl OptionArgs {
    pub fn options(&self) -> Result<ModelOptions, String> {
        let o = ModelOptions {
            deterioration_factor: self.deterioration_factor,
            lower_calorific_value_j_kg: self.lcv_j_kg,
            flight_idle_floor: !self.no_idle_floor,
            constant_gravity: self.constant_gravity,
        };
        o.validate().map_err(|e| e.to_string())?;
        Ok(o)
    }
}

/// A number for CSV output: shortest round-trip form, empty for non-finite.
pub fn csv_number(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// A field as the CSV writer writes it: quoted (quotes doubled) when it holds a comma,
/// a quote or a line break.
pub fn write_csv_field(out: &mut Vec<u8>, field: &[u8]) {
    if field
        .iter()
        .any(|b| matches!(b, b',' | b'"' | b'\r' | b'\n'))
    {
        out.push(b'"');
        for &b in field {
            if b == b'"' {
                out.push(b'"');
            }
            out.push(b);
        }
        out.push(b'"');
    } else {
        out.extend_from_slice(field);
    }
}
