//! What one trajectory point says, and how a CSV header and row are read into it.
//!
//! Columns are recognised by name, with the unit in the name, or by the names of the
//! ADS-B exports (`traffic`, OpenSky, pyopensky: `altitude` in ft, `groundspeed` in kt,
//! …, see `SOURCE_ALIASES`), or as the user maps them (`ColumnMap::with_roles`);
//! everything is converted to SI (and flight level) here, so the rest of the module
//! never sees a knot or a foot.

use crate::constants::{FOOT_M, KNOT_M_S};
use crate::decimal::{parse_cell_bytes_or_nan, parse_plain_decimal, parse_plain_decimal_bytes};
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
    /// The source's on-ground flag (`None`: no flag, or an empty or unreadable cell).
    pub on_ground: Option<bool>,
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
            on_ground: None,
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
/// The on-ground flag: `true`/`false`, `True`/`False`, `1`/`0`.
pub const ON_GROUND_COLUMN: &str = "on_ground";

/// The names of ADS-B exports (`traffic`'s and pyopensky's DataFrames, OpenSky state
/// vectors as `traffic` writes them) and the column each stands for, with its unit. A
/// unit-suffixed name present in the same file wins (the alias is then carried through
/// only).
pub const SOURCE_ALIASES: [(&str, &str); 8] = [
    // Barometric (pressure) altitude, ft. `geoaltitude` is geometric: carried through.
    ("altitude", "pressure_altitude_ft"),
    ("groundspeed", "groundspeed_kt"),
    ("track", "track_deg"),
    // Barometric vertical rate, ft/min.
    ("vertical_rate", "vertical_rate_ft_min"),
    ("onground", ON_GROUND_COLUMN),
    ("heading", "heading_deg"),
    ("latitude", "latitude_deg"),
    ("longitude", "longitude_deg"),
];

/// Columns of ADS-B exports that could be taken for inputs but are carried through
/// unused, with why (`callsign`, `icao24` and the rest are carried through silently).
const KNOWN_UNUSED: [(&str, &str); 2] = [
    ("geoaltitude", "geometric altitude, not pressure altitude"),
    ("typecode", "the type is the one given with --aircraft"),
];

/// Every name a column can be mapped to with `ColumnMap::with_roles`.
pub fn roles() -> Vec<&'static str> {
    let mut r: Vec<&'static str> = Vec::new();
    r.extend(TIME_COLUMNS);
    r.extend(ALTITUDE_COLUMNS);
    r.extend(SPEED_COLUMNS);
    r.extend(TEMPERATURE_COLUMNS);
    r.extend(VERTICAL_COLUMNS);
    r.extend([
        "wind_speed_m_s",
        "wind_direction_deg",
        "wind_u_m_s",
        "wind_v_m_s",
        "latitude_deg",
        "longitude_deg",
        "heading_deg",
        "track_deg",
        ON_GROUND_COLUMN,
    ]);
    r
}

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
    on_ground: Option<usize>,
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
        Self::with_roles(names, &[])
    }

    /// Like `from_header`, with `roles` (`(NAME, ROLE)`: the column called NAME is read
    /// as the recognised column ROLE, e.g. `("alt", "pressure_altitude_ft")`) applied
    /// first; then the source names of `SOURCE_ALIASES` stand for their columns unless
    /// the file has that column itself. The notes say which names were read as what.
    pub fn with_roles(
        header: &[&str],
        roles: &[(String, String)],
    ) -> Result<ColumnMap, ColumnError> {
        let mut notes = Vec::new();
        let known = self::roles();
        for (name, role) in roles {
            if !known.contains(&role.as_str()) {
                return Err(ColumnError(format!(
                    "--column {name}={role}: unknown role '{role}' (allowed: {})",
                    known.join(", ")
                )));
            }
            if find(header, name).is_none() {
                return Err(ColumnError(format!(
                    "--column {name}={role}: the file has no column '{name}' (found: {})",
                    header.join(", ")
                )));
            }
        }
        let mut resolved: Vec<String> = header.iter().map(|h| h.trim().to_string()).collect();
        for (name, role) in roles {
            for r in resolved.iter_mut() {
                if r == role {
                    // The mapped column takes the role; the original is carried through.
                    *r = format!("{role} (replaced by --column)");
                }
            }
            if let Some(i) = find(header, name) {
                resolved[i] = role.clone();
                notes.push(format!("reading {name} as {role} (--column)"));
            }
        }
        for (alias, canonical) in SOURCE_ALIASES
            .iter()
            .copied()
            .chain([("on_ground", ON_GROUND_COLUMN)])
        {
            let Some(i) = resolved.iter().position(|r| r == alias) else {
                continue;
            };
            // A unit-suffixed column of the same group wins.
            let group: &[&str] = [
                &ALTITUDE_COLUMNS[..],
                &SPEED_COLUMNS[..],
                &VERTICAL_COLUMNS[..],
            ]
            .into_iter()
            .find(|g| g.contains(&canonical))
            .unwrap_or(&[]);
            let winner = std::iter::once(canonical)
                .chain(group.iter().copied())
                .find(|c| resolved.iter().any(|r| r == c));
            if let Some(winner) = winner {
                if alias != canonical {
                    notes.push(format!(
                        "{alias}: carried through only ({winner} is present and wins)"
                    ));
                }
                continue;
            }
            resolved[i] = canonical.to_string();
            if alias != canonical {
                notes.push(format!("reading {alias} as {canonical}"));
            }
        }
        for (name, why) in KNOWN_UNUSED {
            if find(header, name).is_some() {
                notes.push(format!("{name}: carried through only ({why})"));
            }
        }
        let refs: Vec<&str> = resolved.iter().map(String::as_str).collect();
        let names = &refs[..];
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
            on_ground: find(names, ON_GROUND_COLUMN),
            notes,
        })
    }

    /// Reads one row; an empty, missing or unreadable cell becomes NaN (never an error).
    pub fn parse_row<'r>(&self, field: impl Fn(usize) -> Option<&'r str>) -> Sample {
        self.parse_row_bytes(|i| field(i).map(str::as_bytes))
    }

    /// [`parse_row`](Self::parse_row) of cells as bytes (a cell that is not UTF-8 reads
    /// as missing): numbers and timestamps are read from the bytes, without a UTF-8
    /// check of cells that are plain ASCII numbers.
    pub fn parse_row_bytes<'r>(&self, field: impl Fn(usize) -> Option<&'r [u8]>) -> Sample {
        let num = |i: usize| -> f64 { field(i).map_or(f64::NAN, parse_cell_bytes_or_nan) };
        let time_s = match self.time.1 {
            TimeKind::Seconds => num(self.time.0),
            TimeKind::Timestamp => field(self.time.0).map_or(f64::NAN, parse_timestamp_bytes_s),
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
            on_ground: self.on_ground.and_then(|i| {
                field(i)
                    .and_then(|b| std::str::from_utf8(b).ok())
                    .and_then(parse_on_ground)
            }),
        }
    }
}

/// An on-ground flag: `true`/`false`, `True`/`False`, `TRUE`/`FALSE`, `1`/`0`; `None`
/// for anything else (empty, unreadable).
pub fn parse_on_ground(text: &str) -> Option<bool> {
    match text.trim() {
        "true" | "True" | "TRUE" | "1" | "1.0" => Some(true),
        "false" | "False" | "FALSE" | "0" | "0.0" => Some(false),
        _ => None,
    }
}

/// A plain-number timestamp at or above this is in milliseconds (Unix ms, as in
/// `traffic`'s JSON and OpenSky's Trino exports): 1e11 s is the year 5138, 1e11 ms
/// is 1973-03-03, so no record of this century is ambiguous.
pub const MILLISECOND_TIMESTAMP_FROM: f64 = 1e11;

/// Seconds from a timestamp: Unix seconds or milliseconds (a plain number; from
/// `MILLISECOND_TIMESTAMP_FROM` on, milliseconds) or ISO 8601 / RFC 3339
/// (`2024-05-14T08:00:00Z`, with an offset, or without one meaning UTC; a space for the
/// `T`). NaN if neither.
pub fn parse_timestamp_s(text: &str) -> f64 {
    match iso_timestamp_s(text.as_bytes()) {
        Some(t) => t,
        None => parse_other_timestamp_s(text),
    }
}

/// [`parse_timestamp_s`] of a cell's bytes; NaN too when they are not UTF-8.
#[inline]
pub fn parse_timestamp_bytes_s(bytes: &[u8]) -> f64 {
    if let Some(t) = iso_timestamp_s(bytes) {
        return t;
    }
    if let Some(x) = parse_plain_decimal_bytes(bytes) {
        return unix_seconds(x);
    }
    std::str::from_utf8(bytes).map_or(f64::NAN, parse_other_timestamp_s)
}

/// A plain-number timestamp in seconds (milliseconds from `MILLISECOND_TIMESTAMP_FROM`).
#[inline]
fn unix_seconds(x: f64) -> f64 {
    if x.abs() >= MILLISECOND_TIMESTAMP_FROM {
        x * 1e-3
    } else {
        x
    }
}

/// The common timestamps read directly: `YYYY-MM-DDTHH:MM:SS` (or a space for the
/// `T`), then `.` and 1 to 9 digits of the second, then `Z`, `+HH:MM`, `-HH:MM` or
/// nothing (UTC), a valid date and time of the years 1900 to 2200; `None` for any other
/// text (then the `time` crate's parsers decide). The seconds are theirs to the bit:
/// the same integer of nanoseconds, converted and scaled the same way.
#[inline]
fn iso_timestamp_s(b: &[u8]) -> Option<f64> {
    let (head, rest) = b.split_first_chunk::<19>()?;
    if head[4] != b'-'
        || head[7] != b'-'
        || !matches!(head[10], b'T' | b' ')
        || head[13] != b':'
        || head[16] != b':'
    {
        return None;
    }
    // Each of the 14 digits below 10 (any other byte wraps to 10 or more).
    let d = head.map(|c| c.wrapping_sub(b'0'));
    let mut largest = 0;
    for i in [0, 1, 2, 3, 5, 6, 8, 9, 11, 12, 14, 15, 17, 18] {
        largest = largest.max(d[i]);
    }
    if largest > 9 {
        return None;
    }
    let two = |i: usize| i64::from(d[i]) * 10 + i64::from(d[i + 1]);
    let year = two(0) * 100 + two(2);
    let (month, day) = (two(5), two(8));
    let (hour, minute, second) = (two(11), two(14), two(17));
    if !(1900..=2200).contains(&year)
        || !(1..=12).contains(&month)
        || day < 1
        || day > days_in_month(year, month)
        || hour > 23
        || minute > 59
        || second > 59
    {
        return None;
    }
    let mut rest = rest;
    let mut nanos = 0i64;
    if let [b'.', tail @ ..] = rest {
        let n = tail.iter().take_while(|c| c.is_ascii_digit()).count();
        if n == 0 || n > 9 {
            return None;
        }
        for &c in &tail[..n] {
            nanos = nanos * 10 + i64::from(c - b'0');
        }
        nanos *= 10i64.pow(9 - n as u32);
        rest = &tail[n..];
    }
    let offset_s = match *rest {
        [] | [b'Z'] => 0,
        [sign @ (b'+' | b'-'), h1, h2, b':', m1, m2] => {
            let two = |a: u8, b: u8| {
                let (a, b) = (a.wrapping_sub(b'0'), b.wrapping_sub(b'0'));
                (a < 10 && b < 10).then_some(i64::from(a) * 10 + i64::from(b))
            };
            let (h, m) = (two(h1, h2)?, two(m1, m2)?);
            if h > 23 || m > 59 {
                return None;
            }
            let s = h * 3600 + m * 60;
            if sign == b'-' {
                -s
            } else {
                s
            }
        }
        _ => return None,
    };
    let days = days_from_civil(year, month, day);
    let seconds = days * 86_400 + hour * 3600 + minute * 60 + second - offset_s;
    // As `time`: `unix_timestamp_nanos() as f64 * 1e-9` (exact in i64 up to 2262).
    Some((seconds * 1_000_000_000 + nanos) as f64 * 1e-9)
}

/// Days in `month` (1 to 12) of `year` (Gregorian, from 1900 on).
#[inline(always)]
fn days_in_month(year: i64, month: i64) -> i64 {
    const DAYS: [i64; 12] = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    let y = year as u64;
    let leap = y.is_multiple_of(4) && (!y.is_multiple_of(100) || y.is_multiple_of(400));
    DAYS[(month - 1) as usize % 12] + i64::from(leap && month == 2)
}

/// Days from 1970-01-01 to a Gregorian date of the years 1900 to 2200 (years counted
/// from March, so that the leap day ends the year: the usual civil-calendar
/// arithmetic, here in unsigned integers).
#[inline(always)]
fn days_from_civil(year: i64, month: i64, day: i64) -> i64 {
    let y = (if month <= 2 { year - 1 } else { year }) as u64;
    let m = month as u64;
    let era = y / 400;
    let year_of_era = y % 400;
    let day_of_year = (153 * ((m + 9) % 12) + 2) / 5 + day as u64 - 1;
    let day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
    (era * 146_097 + day_of_era) as i64 - 719_468
}

/// The timestamps `iso_timestamp_s` leaves: plain numbers, then the `time` crate's
/// RFC 3339 and ISO 8601 parsers.
#[cold]
fn parse_other_timestamp_s(text: &str) -> f64 {
    use time::format_description::well_known::{Iso8601, Rfc3339};
    let s = text.trim();
    if s.is_empty() {
        return f64::NAN;
    }
    if let Some(x) = parse_plain_decimal(s).or_else(|| s.parse::<f64>().ok()) {
        return unix_seconds(x);
    }
    let to_s = |t: time::OffsetDateTime| t.unix_timestamp_nanos() as f64 * 1e-9;
    // A space instead of the 'T' is common in exports (`2021-10-07 13:45:04+00:00`).
    let t_form = s.replacen(' ', "T", 1);
    for form in [s, t_form.as_str()] {
        if let Ok(t) = time::OffsetDateTime::parse(form, &Rfc3339) {
            return to_s(t);
        }
        if let Ok(t) = time::OffsetDateTime::parse(form, &Iso8601::DEFAULT) {
            return to_s(t);
        }
    }
    // No offset: UTC.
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
        // traffic's CSV export and its JSON's Unix milliseconds.
        assert_eq!(
            parse_timestamp_s("2021-10-07 13:45:04+00:00"),
            1_633_614_304.0
        );
        assert_eq!(parse_timestamp_s("1633614304000"), 1_633_614_304.0);
        assert_eq!(parse_timestamp_s("1633614304500"), 1_633_614_304.5);
        assert_eq!(parse_timestamp_s("99999999999"), 99_999_999_999.0);
        assert!(parse_timestamp_s("").is_nan());
    }

    #[test]
    fn common_timestamps_read_as_the_time_crate_reads_them() {
        // Dates and times valid and not (month 13, 31 April, 29 February of 1900, 2023,
        // 2024 and 2000, hour 24, second 60), fractions of 0 to 12 digits, offsets
        // of every hour 0 to 29, Z and z, the T, t or a space: wherever the direct
        // reading answers, the time crate gives the same bits.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move |n: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % n
        };
        let mut direct = 0;
        for _ in 0..200_000 {
            let year = match next(2) {
                0 => [1899, 1900, 1970, 2000, 2023, 2024, 2100, 2200, 2201][next(9) as usize],
                _ => 1890 + next(320),
            };
            let (month, day) = (next(14), next(33));
            let (hour, minute, second) = (next(26), next(62), next(62));
            let sep = [" ", "T", "T", "t"][next(4) as usize];
            let mut text =
                format!("{year:04}-{month:02}-{day:02}{sep}{hour:02}:{minute:02}:{second:02}");
            let digits = next(13);
            if digits > 0 && next(2) == 0 {
                text.push('.');
                for _ in 0..digits {
                    text.push(char::from(b'0' + next(10) as u8));
                }
            }
            match next(6) {
                0 => {}
                1 => text.push('Z'),
                2 => text.push('z'),
                3 => text.push_str("+00:00"),
                _ => {
                    let sign = ["+", "-"][next(2) as usize];
                    text.push_str(&format!("{sign}{:02}:{:02}", next(30), next(62)));
                }
            }
            let general = parse_other_timestamp_s(&text);
            if let Some(t) = iso_timestamp_s(text.as_bytes()) {
                assert_eq!(t.to_bits(), general.to_bits(), "{text}");
                direct += 1;
            }
            assert_eq!(
                parse_timestamp_s(&text).to_bits(),
                general.to_bits(),
                "{text}"
            );
            assert_eq!(
                parse_timestamp_bytes_s(text.as_bytes()).to_bits(),
                general.to_bits(),
                "{text}"
            );
        }
        assert!(direct > 10_000, "{direct}");
        // The leap days, the ends of months and years.
        for (text, want) in [
            ("2024-02-29T00:00:00Z", 1_709_164_800.0),
            ("2000-02-29 23:59:59+00:00", 951_868_799.0),
            ("1999-12-31T23:59:59.999999999Z", 946_684_799.999_999_999),
            ("1970-01-01T00:00:00Z", 0.0),
            ("1969-12-31T23:59:59Z", -1.0),
            ("2024-05-14T10:00:00+02:00", 1_715_673_600.0),
            ("2024-05-14T05:30:00-02:30", 1_715_673_600.0),
        ] {
            assert!(iso_timestamp_s(text.as_bytes()).is_some(), "{text}");
            assert_eq!(parse_timestamp_s(text), want, "{text}");
            assert_eq!(parse_other_timestamp_s(text), want, "{text}");
        }
        for text in [
            "2023-02-29T00:00:00Z",
            "1900-02-29T00:00:00Z",
            "2024-04-31T00:00:00Z",
        ] {
            assert!(iso_timestamp_s(text.as_bytes()).is_none(), "{text}");
            assert!(parse_timestamp_s(text).is_nan(), "{text}");
        }
        // Bytes that are not UTF-8, white space, numbers.
        assert!(parse_timestamp_bytes_s(b"2024-05-14T08:00:00\xff").is_nan());
        assert_eq!(
            parse_timestamp_bytes_s(b" 2024-05-14T08:00:00Z "),
            1_715_673_600.0
        );
        assert_eq!(parse_timestamp_bytes_s(b"1633614304500"), 1_633_614_304.5);
        assert_eq!(parse_timestamp_bytes_s(b" 1e3"), 1000.0);
        assert!(parse_timestamp_bytes_s(b"").is_nan());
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
    fn traffic_export_names() {
        // The header of a `traffic` Flight written with to_csv().
        let names = [
            "timestamp",
            "icao24",
            "callsign",
            "latitude",
            "longitude",
            "altitude",
            "geoaltitude",
            "groundspeed",
            "track",
            "vertical_rate",
            "onground",
        ];
        let map = ColumnMap::from_header(&names).unwrap();
        let text = map.notes.join("; ");
        for expected in [
            "reading altitude as pressure_altitude_ft",
            "reading groundspeed as groundspeed_kt",
            "reading vertical_rate as vertical_rate_ft_min",
            "reading onground as on_ground",
            "geoaltitude: carried through only",
        ] {
            assert!(text.contains(expected), "{text}");
        }
        let row = [
            "2021-10-07 13:45:04+00:00",
            "4400ec",
            "EJU53MF",
            "48.72",
            "2.38",
            "2525",
            "2700",
            "151",
            "265",
            "-768",
            "False",
        ];
        let s = map.parse_row(|i| row.get(i).copied());
        assert_eq!(s.time_s, 1_633_614_304.0);
        assert_eq!(s.flight_level, 25.25);
        assert_eq!(s.speed, Speed::Ground(151.0 * KNOT_M_S));
        assert_eq!(s.track_deg, Some(265.0));
        assert_eq!(s.vertical, Vertical::PressureAltitudeRate(-768.0));
        assert_eq!(s.latitude_deg, Some(48.72));
        assert_eq!(s.on_ground, Some(false));
        for (text, flag) in [
            ("True", Some(true)),
            ("1", Some(true)),
            ("0", Some(false)),
            ("", None),
            ("x", None),
        ] {
            assert_eq!(parse_on_ground(text), flag);
        }
        // A unit-suffixed column wins over the source name, which is carried through.
        let map = ColumnMap::from_header(&["time_s", "altitude", "flight_level", "mach"]).unwrap();
        let s = map.parse_row(|i| ["0", "35000", "340", "0.78"].get(i).copied());
        assert_eq!(s.flight_level, 340.0);
        assert!(map
            .notes
            .iter()
            .any(|n| n.contains("altitude: carried through only")));
        // --column maps any name; an unknown role or a missing column is named.
        let roles = [("alt_m".to_string(), "pressure_altitude_m".to_string())];
        let map = ColumnMap::with_roles(&["time_s", "alt_m", "mach"], &roles).unwrap();
        let s = map.parse_row(|i| ["0", "3048", "0.5"].get(i).copied());
        assert!((s.flight_level - 100.0).abs() < 1e-9);
        let bad = [("alt_m".to_string(), "height".to_string())];
        let e = ColumnMap::with_roles(&["time_s", "alt_m", "mach"], &bad).unwrap_err();
        assert!(e.0.contains("unknown role 'height'"), "{e}");
        let bad = [("alt".to_string(), "flight_level".to_string())];
        let e = ColumnMap::with_roles(&["time_s", "alt_m", "mach"], &bad).unwrap_err();
        assert!(e.0.contains("no column 'alt'"), "{e}");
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
