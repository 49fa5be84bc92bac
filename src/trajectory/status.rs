//! What happened to each point: computed, Section 8, on the ground, filtered or bridged.

use crate::flags::ModelFlags;
use crate::lto::LtoMode;
use serde::Serialize;
use std::fmt;

named_enum! {
    /// Why a point could not be used; it is bridged (the integration goes from the last
    /// good point to the next, and the point gets the interpolated mass).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
    #[serde(rename_all = "snake_case")]
    pub enum BadData {
        /// Time missing or unreadable.
        InvalidTime => "invalid_time",
        /// Same time as the previous point.
        DuplicateTime => "duplicate_time",
        /// Earlier than the previous point; or one of at most 4 consecutive points later
        /// than the point after them, which continues from the one before them (a forward
        /// glitch).
        TimeNotMonotonic => "time_not_monotonic",
        /// Flight level missing, NaN or outside −20 to 650.
        InvalidAltitude => "invalid_altitude",
        /// Speed missing, negative or impossible (above M 0.99 or 350 m/s true airspeed,
        /// or slower than flight above FL 150).
        InvalidSpeed => "invalid_speed",
        /// Ground track missing (needed with a ground speed).
        InvalidTrack => "invalid_track",
        /// Temperature missing or outside 150–350 K (ISA deviation beyond ±80 K).
        InvalidTemperature => "invalid_temperature",
        /// Given rate of climb missing or beyond ±150 m/s.
        InvalidVerticalRate => "invalid_vertical_rate",
        /// Wind missing or above 200 m/s.
        InvalidWind => "invalid_wind",
        InvalidLatitude => "invalid_latitude",
        InvalidHeading => "invalid_heading",
        /// Altitude more than 300 ft from the robust local line through its neighbours.
        SpikeAltitude => "spike_altitude",
        /// Airspeed more than 15 m/s from the robust local line through its neighbours.
        SpikeSpeed => "spike_speed",
        /// The point model refused the derived state (e.g. climb steeper than 30°).
        ModelRejected => "model_rejected",
        /// Part of an altitude burst: the altitude left the last trusted one faster than any
        /// transport climbs or descends (`garbage`).
        AltitudeBurst => "altitude_burst",
        /// Above the type's (FL)MO by more than the margin (`garbage`).
        AboveCeiling => "above_ceiling",
        /// Airborne but far below any flight speed at that level (`garbage`).
        BelowMinimumSpeed => "below_minimum_speed",
    }
}

/// What exactly was wrong with a bridged point, for its status text.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Detail {
    /// The quantity as the processor sees it, with its unit (`flight_level`, `mach`,
    /// `calibrated_airspeed_m_s`, `time_s`, …).
    pub field: &'static str,
    /// Its value (NaN: missing or unreadable).
    pub value: f64,
    pub context: Context,
}

/// Why `Detail::value` was refused.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Context {
    /// Outside the accepted range, e.g. `-20..650`.
    Allowed(&'static str),
    /// Same time as the previous point.
    Repeated,
    /// Earlier than the previous point, whose time this is.
    BeforePrevious(f64),
    /// Later than the point after it (or after the run of points stamped ahead it
    /// belongs to), whose time this is (a forward glitch).
    AfterNext(f64),
    /// Farther than `allowed` from the robust local line through the neighbours, whose
    /// value at the point is `fit`.
    Spike { fit: f64, allowed: f64 },
    /// Outside `lo..hi` (limits that depend on the type or the point).
    Range(f64, f64),
    /// An altitude burst: away from the trusted flight level `from`, `dt_s` earlier,
    /// faster than any transport climbs or descends.
    Burst { from: f64, dt_s: f64 },
}

impl Detail {
    pub fn allowed(field: &'static str, value: f64, allowed: &'static str) -> Self {
        Detail {
            field,
            value,
            context: Context::Allowed(allowed),
        }
    }
}

/// A bad point: why, and the value that made it so.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BadPoint {
    pub reason: BadData,
    pub detail: Detail,
}

impl BadPoint {
    pub fn new(reason: BadData, field: &'static str, value: f64, allowed: &'static str) -> Self {
        BadPoint {
            reason,
            detail: Detail::allowed(field, value, allowed),
        }
    }
}

/// A number in a status: six significant digits at most, no exponent, no comma.
fn short(x: f64) -> String {
    if x.is_nan() {
        return "missing".into();
    }
    if !x.is_finite() || x.abs() >= 1e15 {
        return format!("{x:e}");
    }
    let digits = if x == 0.0 {
        0
    } else {
        (5 - x.abs().log10().floor() as i32).clamp(0, 12) as usize
    };
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

impl fmt::Display for Detail {
    /// `flight_level=35000 (allowed -20..650)`, `time_s=451 (previous point at 460)`,
    /// `flight_level=362 (local fit 350 ±3)`; no commas, so a CSV cell needs no quotes.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.field, short(self.value))?;
        match self.context {
            Context::Allowed(range) => write!(f, " (allowed {range})"),
            Context::Repeated => f.write_str(" (repeats the previous point)"),
            Context::BeforePrevious(t) => write!(f, " (previous point at {})", short(t)),
            Context::AfterNext(t) => write!(f, " (next point at {})", short(t)),
            Context::Spike { fit, allowed } => {
                write!(f, " (local fit {} ±{})", short(fit), short(allowed))
            }
            Context::Range(lo, hi) => write!(f, " (allowed {}..{})", short(lo), short(hi)),
            Context::Burst { from, dt_s } => write!(
                f,
                " (flight level {} {} s before: beyond {} ft/min)",
                short(from),
                short(dt_s),
                short(super::garbage::MAX_VERTICAL_RATE_FT_MIN)
            ),
        }
    }
}

named_enum! {
    /// Why a point is on the ground although its airspeed alone would not say so.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
    #[serde(rename_all = "snake_case")]
    pub enum GroundReason {
        /// The source's on-ground flag says so (its altitude and speed are not used).
        OnGroundFlag => "on_ground_flag",
        /// No altitude (an ADS-B surface position), next to ground rows or to a touchdown
        /// or lift-off at low altitude.
        NoAltitude => "ground_no_altitude",
        /// On the ground after a touchdown with the speed of the touchdown still repeated
        /// (a stale ground speed).
        StaleSpeed => "stale_speed",
    }
}

/// How a point entered the fuel integration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum StatusKind {
    /// Clean-configuration model (Sections 2–7), integrated.
    Ok,
    /// The Section 8 fuel flow of this mode, integrated: below FL 30 with `lto`, and the
    /// take-off roll (`take_off`) always.
    Lto(&'static str),
    /// On the ground: no fuel, or the ICAO idle fuel flow with `taxi_fuel`.
    Ground,
    /// Computed but outside the relaxed envelope with `filter_envelope`: bridged.
    Filtered,
    /// Bad data: bridged.
    Bridged(BadData),
}

/// The status of one point: its kind, the model's validity flags and what is unusual
/// about the interval that ends at it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Status {
    pub kind: StatusKind,
    pub model_flags: ModelFlags,
    /// For a bridged point: the field, its value and why it was refused.
    pub detail: Option<Detail>,
    /// The point follows a gap in the sampling: an interval longer than the smoothing
    /// window, than `GAP_INTERVAL_FACTOR` typical intervals and than `GAP_MIN_S`.
    pub after_gap: bool,
    /// Too few neighbours within the spike test's window to tell a spike from a
    /// manoeuvre (fewer than 2 on each side and fewer than 4 on either): used as
    /// recorded.
    pub spike_unchecked: bool,
    /// The integration interval ending here (from the last good point) is longer than
    /// `LONG_INTERVAL_S`: the state was interpolated linearly over it.
    pub long_interval: bool,
    /// The integrated mass would have dropped below `MASS_FLOOR_FRACTION` of MTOM: it
    /// is held there and no more fuel is counted.
    pub mass_floor: bool,
    /// Why a `Ground` point is on the ground, when its airspeed alone does not say so.
    pub ground: Option<GroundReason>,
    /// The first row of a flight after a ground stop (flights 2, 3, …).
    pub new_flight: bool,
}

impl Status {
    pub fn new(kind: StatusKind) -> Self {
        Status {
            kind,
            model_flags: ModelFlags::empty(),
            detail: None,
            after_gap: false,
            spike_unchecked: false,
            long_interval: false,
            mass_floor: false,
            ground: None,
            new_flight: false,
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
    /// `ground|on_ground_flag`, `filtered`,
    /// `bridged|invalid_altitude:flight_level=35000 (allowed -20..650)`, each followed
    /// by `|after_gap`, `|spike_unchecked`, `|long_interval`, `|mass_floor`,
    /// `|new_flight` when they apply.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            StatusKind::Ok => f.write_str("ok")?,
            StatusKind::Lto(mode) => write!(f, "lto|{mode}")?,
            StatusKind::Ground => {
                f.write_str("ground")?;
                if let Some(g) = self.ground {
                    write!(f, "|{}", g.name())?;
                }
            }
            StatusKind::Filtered => f.write_str("filtered")?,
            StatusKind::Bridged(b) => {
                write!(f, "bridged|{}", b.name())?;
                if let Some(d) = &self.detail {
                    write!(f, ":{d}")?;
                }
            }
        }
        if !self.model_flags.is_empty() {
            write!(f, "|{}", self.model_flags)?;
        }
        for (on, name) in [
            (self.after_gap, "after_gap"),
            (self.spike_unchecked, "spike_unchecked"),
            (self.long_interval, "long_interval"),
            (self.mass_floor, "mass_floor"),
            (self.new_flight, "new_flight"),
        ] {
            if on {
                write!(f, "|{name}")?;
            }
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
        s.long_interval = true;
        assert_eq!(s.to_string(), "ok|flight_idle|after_gap|long_interval");
        s.spike_unchecked = true;
        assert_eq!(
            s.to_string(),
            "ok|flight_idle|after_gap|spike_unchecked|long_interval"
        );
        let mut b = Status::new(StatusKind::Bridged(BadData::ModelRejected));
        b.detail = Some(Detail::allowed("rate_of_climb_m_s", 200.0, "-150..150"));
        assert_eq!(
            b.to_string(),
            "bridged|model_rejected:rate_of_climb_m_s=200 (allowed -150..150)"
        );
        assert_eq!(
            Status::new(StatusKind::Lto(lto_token(&crate::lto::CLIMB_OUT))).to_string(),
            "lto|climb_out"
        );
        assert!(!b.is_integrated() && s.is_integrated());
    }

    #[test]
    fn details_name_the_value_and_the_range() {
        let d = |field, value, context| Detail {
            field,
            value,
            context,
        };
        assert_eq!(
            d("flight_level", 35000.0, Context::Allowed("-20..650")).to_string(),
            "flight_level=35000 (allowed -20..650)"
        );
        assert_eq!(
            d("mach", f64::NAN, Context::Allowed("0..0.99")).to_string(),
            "mach=missing (allowed 0..0.99)"
        );
        assert_eq!(
            d("time_s", 1.0e6, Context::AfterNext(1801.0)).to_string(),
            "time_s=1000000 (next point at 1801)"
        );
        assert_eq!(
            d("time_s", 451.0, Context::BeforePrevious(460.0)).to_string(),
            "time_s=451 (previous point at 460)"
        );
        let spike = Context::Spike {
            fit: 350.012345,
            allowed: 3.0,
        };
        assert_eq!(
            d("flight_level", 362.0, spike).to_string(),
            "flight_level=362 (local fit 350.012 ±3)"
        );
        assert_eq!(
            d(
                "calibrated_airspeed_m_s",
                308.666_64,
                Context::Allowed("0..300")
            )
            .to_string(),
            "calibrated_airspeed_m_s=308.667 (allowed 0..300)"
        );
        assert_eq!(short(0.000_123_456_78), "0.000123457");
        assert_eq!(short(-0.5), "-0.5");
        assert_eq!(short(0.0), "0");
    }
}
