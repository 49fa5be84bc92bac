//! What happened to each point: computed, Section 8, on the ground, filtered or bridged.

use crate::flags::ModelFlags;
use crate::lto::LtoMode;
use serde::Serialize;
use std::fmt;

/// Why a point could not be used; it is bridged (the integration goes from the last
/// good point to the next, and the point gets the interpolated mass).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BadData {
    /// Time missing or unreadable.
    InvalidTime,
    /// Same time as the previous point.
    DuplicateTime,
    /// Earlier than the previous point.
    TimeNotMonotonic,
    /// Flight level missing, NaN or outside −20 to 650.
    InvalidAltitude,
    /// Speed missing, negative or impossible (above M 0.99 or 350 m/s true airspeed,
    /// or slower than flight above FL 150).
    InvalidSpeed,
    /// Ground track missing (needed with a ground speed).
    InvalidTrack,
    /// Temperature missing or outside 150–350 K (ISA deviation beyond ±80 K).
    InvalidTemperature,
    /// Given rate of climb missing or beyond ±150 m/s.
    InvalidVerticalRate,
    /// Wind missing or above 200 m/s.
    InvalidWind,
    InvalidLatitude,
    InvalidHeading,
    /// Altitude more than 300 ft from the running median of its neighbours.
    SpikeAltitude,
    /// Airspeed more than 15 m/s from the running median of its neighbours.
    SpikeSpeed,
    /// The point model refused the derived state (e.g. climb steeper than 30°).
    ModelRejected,
}

impl BadData {
    pub const ALL: [BadData; 14] = [
        BadData::InvalidTime,
        BadData::DuplicateTime,
        BadData::TimeNotMonotonic,
        BadData::InvalidAltitude,
        BadData::InvalidSpeed,
        BadData::InvalidTrack,
        BadData::InvalidTemperature,
        BadData::InvalidVerticalRate,
        BadData::InvalidWind,
        BadData::InvalidLatitude,
        BadData::InvalidHeading,
        BadData::SpikeAltitude,
        BadData::SpikeSpeed,
        BadData::ModelRejected,
    ];

    pub fn name(self) -> &'static str {
        match self {
            BadData::InvalidTime => "invalid_time",
            BadData::DuplicateTime => "duplicate_time",
            BadData::TimeNotMonotonic => "time_not_monotonic",
            BadData::InvalidAltitude => "invalid_altitude",
            BadData::InvalidSpeed => "invalid_speed",
            BadData::InvalidTrack => "invalid_track",
            BadData::InvalidTemperature => "invalid_temperature",
            BadData::InvalidVerticalRate => "invalid_vertical_rate",
            BadData::InvalidWind => "invalid_wind",
            BadData::InvalidLatitude => "invalid_latitude",
            BadData::InvalidHeading => "invalid_heading",
            BadData::SpikeAltitude => "spike_altitude",
            BadData::SpikeSpeed => "spike_speed",
            BadData::ModelRejected => "model_rejected",
        }
    }
}

/// How a point entered the fuel integration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum StatusKind {
    /// Clean-configuration model (Sections 2–7), integrated.
    Ok,
    /// Below FL 30 with `lto`: the Section 8 fuel flow of this mode, integrated.
    Lto(&'static str),
    /// On the ground: no fuel, or the ICAO idle fuel flow with `taxi_fuel`.
    Ground,
    /// Computed but outside the relaxed envelope with `filter_envelope`: bridged.
    Filtered,
    /// Bad data: bridged.
    Bridged(BadData),
}

/// The status of one point: its kind, the model's validity flags and whether it follows
/// a gap longer than the smoothing window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Status {
    pub kind: StatusKind,
    pub model_flags: ModelFlags,
    /// For `ModelRejected`: the field the model named.
    pub rejected_field: Option<&'static str>,
    pub after_gap: bool,
}

impl Status {
    pub fn new(kind: StatusKind) -> Self {
        Status {
            kind,
            model_flags: ModelFlags::empty(),
            rejected_field: None,
            after_gap: false,
        }
    }

    /// Whether the point's own fuel flow entered the integration.
    pub fn is_integrated(&self) -> bool {
        matches!(
            self.kind,
            StatusKind::Ok | StatusKind::Lto(_) | StatusKind::Ground
        )
    }
}

/// The LTO mode name used in statuses (`take-off` → `take_off`).
pub fn lto_token(mode: &LtoMode) -> &'static str {
    match mode.name {
        "take-off" => "take_off",
        "climb-out" => "climb_out",
        _ => "approach",
    }
}

impl fmt::Display for Status {
    /// `ok`, `ok|flight_idle|below_clean_altitude`, `lto|climb_out`, `ground`,
    /// `filtered`, `bridged|duplicate_time`, `bridged|model_rejected:rate_of_climb_m_s`,
    /// each followed by `|after_gap` when it applies.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            StatusKind::Ok => f.write_str("ok")?,
            StatusKind::Lto(mode) => write!(f, "lto|{mode}")?,
            StatusKind::Ground => f.write_str("ground")?,
            StatusKind::Filtered => f.write_str("filtered")?,
            StatusKind::Bridged(b) => {
                write!(f, "bridged|{}", b.name())?;
                if let Some(field) = self.rejected_field {
                    write!(f, ":{field}")?;
                }
            }
        }
        if !self.model_flags.is_empty() {
            write!(f, "|{}", self.model_flags)?;
        }
        if self.after_gap {
            f.write_str("|after_gap")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_text() {
        let mut s = Status::new(StatusKind::Ok);
        assert_eq!(s.to_string(), "ok");
        s.model_flags = ModelFlags::FLIGHT_IDLE;
        s.after_gap = true;
        assert_eq!(s.to_string(), "ok|flight_idle|after_gap");
        let mut b = Status::new(StatusKind::Bridged(BadData::ModelRejected));
        b.rejected_field = Some("rate_of_climb_m_s");
        assert_eq!(b.to_string(), "bridged|model_rejected:rate_of_climb_m_s");
        assert_eq!(
            Status::new(StatusKind::Lto(lto_token(&crate::lto::CLIMB_OUT))).to_string(),
            "lto|climb_out"
        );
        assert!(!b.is_integrated() && s.is_integrated());
    }
}
