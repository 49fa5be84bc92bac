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
    if needs_quotes(field) {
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

/// The high bit of each byte of `word` that equals `b`, the others zero (exact: no carry
/// crosses a byte, since the low seven bits are added apart from the high one). Eight
/// bytes tested at once in plain 64-bit arithmetic.
#[inline(always)]
pub fn bytes_equal(word: u64, b: u8) -> u64 {
    const ONES: u64 = 0x0101_0101_0101_0101;
    const LOW7: u64 = 0x7f7f_7f7f_7f7f_7f7f;
    const HIGH: u64 = 0x8080_8080_8080_8080;
    let x = word ^ (ONES * u64::from(b));
    !(((x & LOW7) + LOW7) | x) & HIGH
}

/// Whether `field` holds a comma, a quote, a carriage return or a line feed: eight bytes
/// at a time in a 64-bit word, then byte by byte.
#[inline]
pub fn needs_quotes(field: &[u8]) -> bool {
    let equal = bytes_equal;
    let mut words = field.chunks_exact(8);
    for word in &mut words {
        let word = u64::from_le_bytes(word.try_into().unwrap_or([0; 8]));
        if equal(word, b',') | equal(word, b'"') | equal(word, b'\r') | equal(word, b'\n') != 0 {
            return true;
        }
    }
    words
        .remainder()
        .iter()
        .any(|b| matches!(b, b',' | b'"' | b'\r' | b'\n'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn needs_quotes_finds_each_special_byte_anywhere() {
        let mut next = crate::number::tests::bits(3);
        for len in 0..40 {
            for _ in 0..2_000 {
                let field: Vec<u8> = (0..len)
                    .map(|_| match next() % 16 {
                        0 => [b',', b'"', b'\r', b'\n'][(next() % 4) as usize],
                        _ => next() as u8,
                    })
                    .collect();
                let want = field
                    .iter()
                    .any(|b| matches!(b, b',' | b'"' | b'\r' | b'\n'));
                assert_eq!(needs_quotes(&field), want, "{field:?}");
            }
        }
    }
}
