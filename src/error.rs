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
    /// A file could not be read.
    Io { path: String, message: String },
    /// An iterative solution did not converge (reported, never hidden).
    NoSolution { what: &'static str },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::InvalidInput {
                field,
                value,
                allowed,
            } => write!(f, "{field} = {value} is invalid (allowed: {allowed})"),
            ModelError::UnknownAircraft { code, suggestions } => {
                write!(f, "unknown aircraft type '{code}'")?;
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
            ModelError::Io { path, message } => write!(f, "{path}: {message}"),
            ModelError::NoSolution { what } => write!(f, "no solution found for {what}"),
        }
    }
}

impl std::error::Error for ModelError {}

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

/// Checks that `value` is finite and strictly positive (up to `max`).
#[inline]
pub(crate) fn check_positive(
    field: &'static str,
    value: f64,
    max: f64,
    allowed: &'static str,
) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 && value <= max {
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

    #[test]
    fn messages_name_field_value_and_range() {
        let e = check_range("mach", f64::NAN, 0.0, 1.0, "0 < mach < 1").unwrap_err();
        let s = e.to_string();
        assert!(s.contains("mach") && s.contains("NaN") && s.contains("0 < mach < 1"));
        assert!(check_positive("mass_kg", -1.0, 1e6, "> 0").is_err());
        assert_eq!(check_positive("mass_kg", 5.0, 1e6, "> 0"), Ok(5.0));
    }
}
