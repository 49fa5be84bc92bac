//! What one trajectory point says, and how a CSV header and row are read into it.
//!
//! Columns are recognised by name, with the unit in the name; everything is converted
//! to SI (and flight level) here, so the rest of the module never sees a knot or a foot.

use crate::constants::{FOOT_M, KNOT_M_S};
use crate::performance::AirTemperature;
use std::fmt;

/// How the airspeed of a point is given (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// Flight Mach number.
    Mach(f64),
    /// True airspeed, m/s.
    TrueAirspeed(f64),
    /// Calibrated airspeed, m/s (Appendix B with the point's pressure).
    CalibratedAirspeed(f64),
    /// Ground speed, m/s, with the sample's `track_deg`: the wind triangle, Eq. (14),
    /// gives the horizontal airspeed.
    Ground(f64),
}

/// How the vertical motion of a point is given.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Vertical {
    /// Derived from the flight-level series (smoothed slope and Eq. 15).
    #[default]
    Derive,
    /// True (geometric) rate of climb dh/dt, m/s.
    RateOfClimb(f64),
    /// Rate of change of pressure altitude, ft/min (a barometric vertical speed);
    /// turned into dh/dt by Eq. (15).
    PressureAltitudeRate(f64),
}

/// The wind at a point: speed and the direction it blows *from*.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wind {
    pub speed_m_s: f64,
    /// Meteorological convention: where the wind comes from, deg from true North.
    pub from_deg: f64,
}

/// One input point. NaN in a field means "missing or unreadable"; the processor gives
/// such a point a status and bridges it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s (any origin; Unix seconds for ISO 8601 timestamps).
    pub time_s: f64,
    /// Flight level (pressure altitude in hundreds of feet).
    pub flight_level: f64,
    pub speed: Speed,
    pub temperature: AirTemperature,
    pub vertical: Vertical,
    pub wind: Option<Wind>,
    pub latitude_deg: Option<f64>,
    /// True heading, deg; needed with a wind for the tail-wind component (Eq. 12).
    pub heading_deg: Option<f64>,
    /// Ground track, deg from true North (required with `Speed::Ground`).
    pub track_deg: Option<f64>,
}

impl Sample {
    /// A point with only time, flight level and Mach; everything else at its default.
    pub fn new(time_s: f64, flight_level: f64, speed: Speed) -> Self {
        Sample {
            time_s,
            flight_level,
            speed,
            temperature: AirTemperature::Isa,
            vertical: Vertical::Derive,
            wind: None,
            latitude_deg: None,
            heading_deg: None,
            track_deg: None,
        }
    }
}

/// A header that cannot be used (a whole-file problem, unlike a bad row).
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnError(pub String);

impl fmt::Display for ColumnError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ColumnError {}

#[derive(Debug, Clone, Copy, PartialEq)]
enum TimeKind {
    Seconds,
    Timestamp,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Altitude {
    FlightLevel,
    Feet,
    Metres,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum SpeedKind {
    Mach,
    TasMs,
    TasKt,
    CasKt,
    GroundKt,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum WindColumns {
    SpeedDirection(usize, usize),
    Components(usize, usize),
}

/// The recognised columns, in the order of preference within each group.
pub const TIME_COLUMNS: [&str; 2] = ["time_s", "timestamp"];
pub const ALTITUDE_COLUMNS: [&str; 3] = [
    "flight_level",
    "pressure_altitude_ft",
    "pressure_altitude_m",
];
pub const SPEED_COLUMNS: [&str; 5] = [
    "mach",
    "true_airspeed_m_s",
    "true_airspeed_kt",
    "calibrated_airspeed_kt",
    "groundspeed_kt",
];
pub const TEMPERATURE_COLUMNS: [&str; 2] = ["air_temperature_k", "isa_deviation_k"];
pub const VERTICAL_COLUMNS: [&str; 2] = ["rate_of_climb_m_s", "vertical_rate_ft_min"];

/// Where each recognised quantity is in a CSV row.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnMap {
    time: (usize, TimeKind),
    altitude: (usize, Altitude),
    speed: (usize, SpeedKind),
    track: Option<usize>,
    temperature: Option<(usize, bool)>,
    vertical: Option<(usize, bool)>,
    wind: Option<WindColumns>,
    latitude: Option<usize>,
    heading: Option<usize>,
    /// Which column of each group is used, and which were present but ignored.
    pub notes: Vec<String>,
}

fn find(names: &[&str], wanted: &str) -> Option<usize> {
    names.iter().position(|n| n.trim() == wanted)
}

/// The first of `group` present in `names`, with a note if others are ignored.
fn first_of(
    names: &[&str],
    group: &[&'static str],
    notes: &mut Vec<String>,
) -> Option<(usize, usize)> {
    let present: Vec<(usize, usize)> = group
        .iter()
        .enumerate()
        .filter_map(|(k, g)| find(names, g).map(|i| (k, i)))
        .collect();
    if present.len() > 1 {
        let ignored: Vec<&str> = present[1..].iter().map(|(k, _)| group[*k]).collect();
        notes.push(format!(
            "using {} (also present, carried through only: {})",
            group[present[0].0],
            ignored.join(", ")
        ));
    }
    present.first().copied()
}

impl ColumnMap {
    /// Recognises the columns of a header; fails only if a required group is missing.
    pub fn from_header(names: &[&str]) -> Result<ColumnMap, ColumnError> {
        let mut notes = Vec::new();
        let missing = |what: &str, group: &[&str]| {
            ColumnError(format!(
                "no {what} column: expected one of {} (found: {})",
                group.join(", "),
                names.join(", ")
            ))
        };
        let (k, i) = first_of(names, &TIME_COLUMNS, &mut notes)
            .ok_or_else(|| missing("time", &TIME_COLUMNS))?;
        let time = (
            i,
            if k == 0 {
                TimeKind::Seconds
            } else {
                TimeKind::Timestamp
            },
        );
        let (k, i) = first_of(names, &ALTITUDE_COLUMNS, &mut notes)
            .ok_or_else(|| missing("altitude", &ALTITUDE_COLUMNS))?;
        let altitude = (
            i,
            [Altitude::FlightLevel, Altitude::Feet, Altitude::Metres][k],
        );
        let (k, i) = first_of(names, &SPEED_COLUMNS, &mut notes)
            .ok_or_else(|| missing("speed", &SPEED_COLUMNS))?;
        let kind = [
            SpeedKind::Mach,
            SpeedKind::TasMs,
            SpeedKind::TasKt,
            SpeedKind::CasKt,
            SpeedKind::GroundKt,
        ][k];
        let track = find(names, "track_deg");
        if kind == SpeedKind::GroundKt && track.is_none() {
            return Err(ColumnError(
                "groundspeed_kt needs a track_deg column (ground track, deg from true North)"
                    .into(),
            ));
        }
        let temperature =
            first_of(names, &TEMPERATURE_COLUMNS, &mut notes).map(|(k, i)| (i, k == 0));
        let vertical = first_of(names, &VERTICAL_COLUMNS, &mut notes).map(|(k, i)| (i, k == 0));
        let pair = |a: &str, b: &str| match (find(names, a), find(names, b)) {
            (Some(x), Some(y)) => Ok(Some((x, y))),
            (None, None) => Ok(None),
            _ => Err(ColumnError(format!("{a} and {b} must be given together"))),
        };
        let polar = pair("wind_speed_m_s", "wind_direction_deg")?;
        let components = pair("wind_u_m_s", "wind_v_m_s")?;
        let wind = match (polar, components) {
            (Some((s, d)), c) => {
                if c.is_some() {
                    notes.push("using wind_speed_m_s/wind_direction_deg (wind_u_m_s/wind_v_m_s carried through only)".into());
                }
                Some(WindColumns::SpeedDirection(s, d))
            }
            (None, Some((u, v))) => Some(WindColumns::Components(u, v)),
            (None, None) => None,
        };
        let heading = find(names, "heading_deg");
        if wind.is_some() && heading.is_none() && track.is_none() {
            notes.push(
                "wind given without heading_deg or track_deg: the tail-wind terms of Eq. (13) are taken as zero"
                    .into(),
            );
        }
        Ok(ColumnMap {
            time,
            altitude,
            speed: (i, kind),
            track,
            temperature,
            vertical,
            wind,
            latitude: find(names, "latitude_deg"),
            heading,
            notes,
        })
    }

    /// Reads one row; an empty, missing or unreadable cell becomes NaN (never an error).
    pub fn parse_row<'r>(&self, field: impl Fn(usize) -> Option<&'r str>) -> Sample {
        let num = |i: usize| -> f64 {
            field(i)
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .and_then(|s| s.parse::<f64>().ok())
                .unwrap_or(f64::NAN)
        };
        let time_s = match self.time.1 {
            TimeKind::Seconds => num(self.time.0),
            TimeKind::Timestamp => field(self.time.0).map_or(f64::NAN, parse_timestamp_s),
        };
        let raw = num(self.altitude.0);
        let flight_level = match self.altitude.1 {
            Altitude::FlightLevel => raw,
            Altitude::Feet => raw / 100.0,
            Altitude::Metres => raw / FOOT_M / 100.0,
        };
        let v = num(self.speed.0);
        let speed = match self.speed.1 {
            SpeedKind::Mach => Speed::Mach(v),
            SpeedKind::TasMs => Speed::TrueAirspeed(v),
            SpeedKind::TasKt => Speed::TrueAirspeed(v * KNOT_M_S),
            SpeedKind::CasKt => Speed::CalibratedAirspeed(v * KNOT_M_S),
            SpeedKind::GroundKt => Speed::Ground(v * KNOT_M_S),
        };
        let temperature = match self.temperature {
            None => AirTemperature::Isa,
            Some((i, true)) => AirTemperature::Kelvin(num(i)),
            Some((i, false)) => AirTemperature::IsaDeviation(num(i)),
        };
        let vertical = match self.vertical {
            None => Vertical::Derive,
            Some((i, true)) => Vertical::RateOfClimb(num(i)),
            Some((i, false)) => Vertical::PressureAltitudeRate(num(i)),
        };
        let wind = self.wind.map(|w| match w {
            WindColumns::SpeedDirection(s, d) => Wind {
                speed_m_s: num(s),
                from_deg: num(d),
            },
            WindColumns::Components(u, v) => {
                let (speed_m_s, from_deg) = crate::kinematics::wind_from_components(num(u), num(v));
                Wind {
                    speed_m_s,
                    from_deg,
                }
            }
        });
        Sample {
            time_s,
            flight_level,
            speed,
            temperature,
            vertical,
            wind,
            latitude_deg: self.latitude.map(num),
            heading_deg: self.heading.map(num),
            track_deg: self.track.map(num),
        }
    }
}

/// Seconds from a timestamp: Unix seconds (a plain number) or ISO 8601 / RFC 3339
/// (`2024-05-14T08:00:00Z`, with an offset, or without one meaning UTC). NaN if neither.
pub fn parse_timestamp_s(text: &str) -> f64 {
    use time::format_description::well_known::{Iso8601, Rfc3339};
    let s = text.trim();
    if s.is_empty() {
        return f64::NAN;
    }
    if let Ok(x) = s.parse::<f64>() {
        return x;
    }
    let to_s = |t: time::OffsetDateTime| t.unix_timestamp_nanos() as f64 * 1e-9;
    if let Ok(t) = time::OffsetDateTime::parse(s, &Rfc3339) {
        return to_s(t);
    }
    if let Ok(t) = time::OffsetDateTime::parse(s, &Iso8601::DEFAULT) {
        return to_s(t);
    }
    // No offset: UTC. A space instead of the 'T' is common in exports.
    let t_form = s.replacen(' ', "T", 1);
    if let Ok(t) = time::PrimitiveDateTime::parse(&t_form, &Iso8601::DEFAULT) {
        return to_s(t.assume_utc());
    }
    f64::NAN
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps() {
        assert_eq!(parse_timestamp_s("1715673600"), 1_715_673_600.0);
        assert_eq!(parse_timestamp_s("2024-05-14T08:00:00Z"), 1_715_673_600.0);
        assert_eq!(
            parse_timestamp_s("2024-05-14T10:00:00+02:00"),
            1_715_673_600.0
        );
        assert_eq!(parse_timestamp_s("2024-05-14T08:00:00"), 1_715_673_600.0);
        assert_eq!(parse_timestamp_s("2024-05-14 08:00:01.5"), 1_715_673_601.5);
        assert!(parse_timestamp_s("yesterday").is_nan());
        assert!(parse_timestamp_s("").is_nan());
    }

    #[test]
    fn header_groups_and_units() {
        let names = [
            "timestamp",
            "pressure_altitude_ft",
            "calibrated_airspeed_kt",
            "groundspeed_kt",
            "track_deg",
            "isa_deviation_k",
            "wind_u_m_s",
            "wind_v_m_s",
            "callsign",
        ];
        let map = ColumnMap::from_header(&names).unwrap();
        assert_eq!(map.notes.len(), 1, "{:?}", map.notes);
        let row = [
            "2024-05-14T08:00:00Z",
            "35000",
            "250",
            "450",
            "90",
            "5",
            "10",
            "0",
            "X",
        ];
        let s = map.parse_row(|i| row.get(i).copied());
        assert_eq!(s.flight_level, 350.0);
        assert_eq!(s.speed, Speed::CalibratedAirspeed(250.0 * KNOT_M_S));
        assert_eq!(s.temperature, AirTemperature::IsaDeviation(5.0));
        let w = s.wind.unwrap();
        assert!((w.speed_m_s - 10.0).abs() < 1e-12 && (w.from_deg - 270.0).abs() < 1e-9);
        // Metres and an empty cell.
        let map = ColumnMap::from_header(&["time_s", "pressure_altitude_m", "mach"]).unwrap();
        let s = map.parse_row(|i| ["1", "3048", ""].get(i).copied());
        assert!((s.flight_level - 100.0).abs() < 1e-9);
        assert!(matches!(s.speed, Speed::Mach(m) if m.is_nan()));
    }

    #[test]
    fn missing_groups_are_named() {
        let e = ColumnMap::from_header(&["time_s", "mach"]).unwrap_err();
        assert!(
            e.0.contains("altitude") && e.0.contains("pressure_altitude_ft"),
            "{e}"
        );
        let e = ColumnMap::from_header(&["time_s", "flight_level", "groundspeed_kt"]).unwrap_err();
        assert!(e.0.contains("track_deg"));
        let e = ColumnMap::from_header(&["time_s", "flight_level", "mach", "wind_speed_m_s"])
            .unwrap_err();
        assert!(e.0.contains("wind_direction_deg"));
    }
}
