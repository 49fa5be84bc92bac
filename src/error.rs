//! The crate's error type: every failure names the field, the value and what is allowed.

use std::fmt;

/// Why a computation or a database load could not be done.
///
/// `InvalidInput` carries only `'static` data so that the hot path can return it
/// without allocating.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// An input value is NaN, infinite or outside the range the model accepts.
    InvalidInput {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    /// A mass outside the type's range, 0.2 to 1.5 times its MTOM
    /// (`Aircraft::mass_range_kg`); the field is `mass_kg`.
    MassOutOfRange {
        value: f64,
        /// ICAO type code.
        aircraft: String,
        /// The type's maximum take-off mass, Eq. (49), kg.
        mtom_kg: f64,
    },
    /// No aircraft with this ICAO type code; `suggestions` holds the nearest known codes.
    UnknownAircraft {
        code: String,
        suggestions: Vec<String>,
    },
    /// A row of an aircraft CSV file is unusable. `row` counts data rows from 1.
    Database {
        row: usize,
        column: String,
        value: String,
        reason: String,
    },
    /// An aircraft CSV as a whole is unusable (not one cell of it): too large, not
    /// UTF-8 text, no header, no rows, or a row that cannot be split into its cells.
    /// `source` is the file's path (`None` for CSV text given directly).
    DatabaseFile {
        source: Option<String>,
        reason: String,
    },
    /// A file could not be read.
    Io { path: String, message: String },
    // No variant for a failed iteration: the model's one iteration (the mass-loss term
    // of Eq. 13) cannot fail; if it stops short of its tolerance the point is flagged
    // `MASS_LOSS_NOT_CONVERGED`. The C code 7 and the FMU's model_status -2 stay
    // reserved for it.
}

/// A number as an error message shows it: the shortest text that reads back as the same
/// `f64` (`{}`), but in scientific notation (`{:e}`, also shortest) when |v| ≥ 1e7 or
/// 0 < |v| < 1e-4, so that a mass of 1e300 reads `1e300`, not 301 digits, and 1e-12 not
/// `0.000000000001`; NaN, infinities and zero as `NaN`, `inf`, `-inf`, `0`. A precision
/// (`{:.3}`) is passed on to whichever form is used.
///
/// Every message that echoes a caller's number (`ModelError::InvalidInput`, the C ABI's
/// failures, the CLI's and the FMU's argument checks) formats it with this.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MessageValue(pub f64);

impl MessageValue {
    /// Magnitudes from which on scientific notation is used.
    pub const SCIENTIFIC_FROM: f64 = 1e7;
    /// Nonzero magnitudes below which scientific notation is used.
    pub const SCIENTIFIC_BELOW: f64 = 1e-4;
}

impl fmt::Display for MessageValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let magnitude = self.0.abs();
        // NaN fails both comparisons and infinities are kept out: Display writes them.
        let scientific = magnitude.is_finite()
            && (magnitude >= Self::SCIENTIFIC_FROM
                || (magnitude > 0.0 && magnitude < Self::SCIENTIFIC_BELOW));
        if scientific {
            fmt::LowerExp::fmt(&self.0, f)
        } else {
            fmt::Display::fmt(&self.0, f)
        }
    }
}

/// A text (a cell, a code) as an error message shows it: as written when short, else its first 24
/// characters and its length (a message never echoes a megabyte).
pub fn shown_text(text: &str) -> String {
    const SHOWN: usize = 24;
    match text.char_indices().nth(SHOWN + 8) {
        None => format!("'{text}'"),
        Some(_) => {
            let cut = text
                .char_indices()
                .nth(SHOWN)
                .map_or(text.len(), |(i, _)| i);
            format!("'{}…' ({} characters)", &text[..cut], text.chars().count())
        }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::InvalidInput {
                field,
                value,
                allowed,
            } => write!(
                f,
                "{field} = {} is invalid (allowed: {allowed})",
                MessageValue(*value)
            ),
            ModelError::MassOutOfRange {
                value,
                aircraft,
                mtom_kg,
            } => {
                // Whole kilograms, rounded inwards so that every mass shown is accepted.
                let min = (crate::aircraft::MIN_MASS_FRACTION * mtom_kg).ceil();
                let max = (crate::aircraft::MAX_MASS_FRACTION * mtom_kg).floor();
                write!(
                    f,
                    "mass_kg = {} is invalid (allowed for the {aircraft}: {} to {} kg, {} to {} \
                     times its MTOM of {} kg)",
                    MessageValue(*value),
                    MessageValue(min),
                    MessageValue(max),
                    crate::aircraft::MIN_MASS_FRACTION,
                    crate::aircraft::MAX_MASS_FRACTION,
                    MessageValue(mtom_kg.round()),
                )
            }
            ModelError::UnknownAircraft { code, .. } if code.trim().is_empty() => write!(
                f,
                "the aircraft type code is empty (expected an ICAO type designator such as \
                 A320)"
            ),
            ModelError::UnknownAircraft { code, suggestions } => {
                write!(f, "unknown aircraft type {}", shown_text(code))?;
                if !suggestions.is_empty() {
                    write!(f, "; did you mean {}?", suggestions.join(", "))?;
                }
                Ok(())
            }
            ModelError::Database {
                row,
                column,
                value,
                reason,
            } => write!(
                f,
                "aircraft data row {row}, column '{column}', value '{value}': {reason}"
            ),
            ModelError::DatabaseFile { source, reason } => match source {
                Some(path) => write!(f, "aircraft file '{path}': {reason}"),
                None => write!(f, "aircraft CSV text: {reason}"),
            },
            ModelError::Io { path, message } => write!(f, "{path}: {message}"),
        }
    }
}

impl std::error::Error for ModelError {}

impl ModelError {
    /// The input a value error is about (`InvalidInput` and `MassOutOfRange`).
    pub fn field(&self) -> Option<&'static str> {
        match self {
            ModelError::InvalidInput { field, .. } => Some(field),
            ModelError::MassOutOfRange { .. } => Some("mass_kg"),
            _ => None,
        }
    }
}

/// Checks that `value` is finite and within `[min, max]`; the error names the field.
#[inline]
pub(crate) fn check_range(
    field: &'static str,
    value: f64,
    min: f64,
    max: f64,
    allowed: &'static str,
) -> Result<f64, ModelError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(value)
    } else {
        Err(ModelError::InvalidInput {
            field,
            value,
            allowed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shown(v: f64) -> String {
        MessageValue(v).to_string()
    }

    #[test]
    fn message_values_are_plain_for_ordinary_magnitudes() {
        for (v, text) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0, "1"),
            (-5.0, "-5"),
            (0.78, "0.78"),
            (65_000.0, "65000"),
            (1.2, "1.2"),
            (0.1 + 0.2, "0.30000000000000004"), // shortest round-trip, not rounded
            (1e-4, "0.0001"),                   // the lower bound is plain
            (-1e-4, "-0.0001"),
            (9_999_999.0, "9999999"), // just below the upper bound
            (-9_999_999.5, "-9999999.5"),
        ] {
            assert_eq!(shown(v), text, "{v:?}");
        }
    }

    #[test]
    fn message_values_are_scientific_when_huge_or_tiny() {
        for (v, text) in [
            (1e7, "1e7"), // the upper bound is scientific
            (-1e7, "-1e7"),
            (12_345_678.0, "1.2345678e7"),
            (1e300, "1e300"),
            (-1.5e300, "-1.5e300"),
            (f64::MAX, "1.7976931348623157e308"),
            (9.9e-5, "9.9e-5"),
            (-3e-12, "-3e-12"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (5e-324, "5e-324"), // subnormal
        ] {
            assert_eq!(shown(v), text, "{v:?}");
            assert_eq!(text.parse::<f64>(), Ok(v), "{text} reads back");
        }
    }

    #[test]
    fn message_values_name_nan_and_infinities() {
        assert_eq!(shown(f64::NAN), "NaN");
        assert_eq!(shown(-f64::NAN), "NaN");
        assert_eq!(shown(f64::INFINITY), "inf");
        assert_eq!(shown(f64::NEG_INFINITY), "-inf");
    }

    #[test]
    fn message_values_pass_a_precision_on() {
        assert_eq!(format!("{:.2}", MessageValue(0.785)), "0.79");
        assert_eq!(format!("{:.1}", MessageValue(1e300)), "1.0e300");
    }

    #[test]
    fn a_huge_mass_gives_a_short_message_naming_the_field() {
        let e = crate::ranges::MASS_KG.check(1e300).unwrap_err();
        let s = e.to_string();
        assert_eq!(
            s,
            "mass_kg = 1e300 is invalid (allowed: 0 < mass_kg <= 2e6)"
        );
    }

    #[test]
    fn messages_name_field_value_and_range() {
        let e = check_range("mach", f64::NAN, 0.0, 1.0, "0 < mach < 1").unwrap_err();
        let s = e.to_string();
        assert!(s.contains("mach") && s.contains("NaN") && s.contains("0 < mach < 1"));
        assert!(crate::ranges::MASS_KG.check(-1.0).is_err());
        assert_eq!(crate::ranges::MASS_KG.check(5.0), Ok(5.0));
    }
}
