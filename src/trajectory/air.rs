//! One point's air state from what the sample gives: temperature, airspeed, wind
//! components and gravity, each checked (Appendix B, Eqs 12, 14, A2–A5); the static
//! pressure only where a calibrated airspeed needs it.

use super::input::{Sample, Speed, Vertical};
use super::phases::{GROUND_MAX_FLIGHT_LEVEL, GROUND_SPEED_LIMIT_M_S};
use super::status::{BadData, BadPoint, Context, Detail};
use crate::air_data::mach_from_cas;
use crate::atmosphere::{pressure_from_flight_level, speed_of_sound_m_s};
use crate::constants::G_ISA_M_S2;
use crate::gravity::gravity_at_flight_level_from_m_s2;
use crate::kinematics::{degrees_0_360, ground_vector_off_wind, horizontal_airspeed_m_s};
use crate::performance::{AirTemperature, GroundTrack};
use crate::trig::{sin_cos_deg, sin_cos_deg_each};

use crate::ranges::{
    InputRange, AIR_TEMPERATURE_K, FLIGHT_LEVEL, ISA_DEVIATION_K, LATITUDE_DEG, RATE_OF_CLIMB_M_S,
    SAMPLE_CALIBRATED_AIRSPEED_M_S, SAMPLE_GROUNDSPEED_M_S, SAMPLE_MACH, SAMPLE_TRUE_AIRSPEED_M_S,
    SAMPLE_VERTICAL_RATE_FT_MIN, SAMPLE_WIND_SPEED_M_S,
};

/// The per-point quantities that need no neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirPoint {
    pub flight_level: f64,
    pub temperature: AirTemperature,
    pub air_temperature_k: f64,
    /// At `air_temperature_k`, m/s.
    pub speed_of_sound_m_s: f64,
    /// True airspeed, or with `horizontal` the horizontal airspeed V cos θ, m/s.
    pub speed_m_s: f64,
    pub horizontal: bool,
    /// Tail-wind component along the heading, Eq. (12), m/s (0 without wind).
    pub tailwind_m_s: f64,
    /// Wind vector (where it blows *to*: east, north), m/s, for the wind-rate term.
    pub wind_east_m_s: f64,
    pub wind_north_m_s: f64,
    /// Heading used for Eq. (12), deg (`None`: no wind, or no way to know the heading).
    pub heading_deg: Option<f64>,
    pub vertical: Vertical,
    pub latitude_deg: Option<f64>,
    pub ground_track: Option<GroundTrack>,
    /// Gravity for Eq. (15): local g with a latitude, else (g_SL)_ISA, m/s².
    pub gravity_m_s2: f64,
}

/// The bad point for a value outside `range` (the core's table of ranges): the
/// detail names the field and shows the range as `min..max`.
fn outside(reason: BadData, range: &InputRange, value: f64) -> BadPoint {
    BadPoint {
        reason,
        detail: Detail {
            field: range.field,
            value,
            context: Context::Range(range.min, range.max),
        },
    }
}

/// Heading from ground track, horizontal airspeed and wind (crab angle of the wind
/// triangle): the air vector has no component across the track except the wind's.
fn heading_from_track(
    track_deg: f64,
    horizontal_airspeed_m_s: f64,
    wind_speed_m_s: f64,
    from_deg: f64,
) -> f64 {
    if horizontal_airspeed_m_s <= 0.0 {
        return track_deg;
    }
    // Wind blows towards from + 180°; its component to the right of the track:
    let across = -wind_speed_m_s * sin_cos_deg(from_deg - track_deg).0;
    let crab = (-across / horizontal_airspeed_m_s).clamp(-1.0, 1.0).asin();
    degrees_0_360(track_deg + crab.to_degrees())
}

/// Checks a sample and derives its air state; the error names the reason, the field,
/// its value and the accepted range.
pub fn air_point(s: &Sample, constant_gravity: bool) -> Result<AirPoint, BadPoint> {
    use BadData::*;
    let bad = BadPoint::new;
    let fl = s.flight_level;
    if !FLIGHT_LEVEL.contains(fl) {
        return Err(outside(InvalidAltitude, &FLIGHT_LEVEL, fl));
    }
    let temperature = match s.temperature {
        AirTemperature::Isa => AirTemperature::Isa,
        AirTemperature::IsaDeviation(d) if ISA_DEVIATION_K.contains(d) => s.temperature,
        AirTemperature::Kelvin(t) if AIR_TEMPERATURE_K.contains(t) => s.temperature,
        AirTemperature::IsaDeviation(d) => {
            return Err(outside(InvalidTemperature, &ISA_DEVIATION_K, d))
        }
        AirTemperature::Kelvin(t) => {
            return Err(outside(InvalidTemperature, &AIR_TEMPERATURE_K, t))
        }
    };
    let t = temperature.at_flight_level(fl);
    if !AIR_TEMPERATURE_K.contains(t) {
        return Err(outside(InvalidTemperature, &AIR_TEMPERATURE_K, t));
    }
    let a = speed_of_sound_m_s(t);
    let latitude_deg = match s.latitude_deg {
        Some(lat) if LATITUDE_DEG.contains(lat) => Some(lat),
        Some(lat) => return Err(outside(InvalidLatitude, &LATITUDE_DEG, lat)),
        None => None,
    };
    let heading = match s.heading_deg {
        Some(h) if h.is_finite() => Some(degrees_0_360(h)),
        Some(h) => return Err(bad(InvalidHeading, "heading_deg", h, "any finite angle")),
        None => None,
    };
    let track = match s.track_deg {
        Some(x) if x.is_finite() => Some(degrees_0_360(x)),
        Some(x) => return Err(bad(InvalidTrack, "track_deg", x, "any finite angle")),
        None => None,
    };
    let wind = match s.wind {
        Some(w) if SAMPLE_WIND_SPEED_M_S.contains(w.speed_m_s) && w.from_deg.is_finite() => Some(w),
        Some(w) if !SAMPLE_WIND_SPEED_M_S.contains(w.speed_m_s) => {
            return Err(outside(InvalidWind, &SAMPLE_WIND_SPEED_M_S, w.speed_m_s))
        }
        Some(w) => {
            return Err(bad(
                InvalidWind,
                "wind_direction_deg",
                w.from_deg,
                "any finite angle",
            ))
        }
        None => None,
    };
    let vertical = match s.vertical {
        Vertical::Derive => Vertical::Derive,
        Vertical::RateOfClimb(r) if RATE_OF_CLIMB_M_S.contains(r) => s.vertical,
        Vertical::PressureAltitudeRate(r) if SAMPLE_VERTICAL_RATE_FT_MIN.contains(r) => s.vertical,
        Vertical::RateOfClimb(r) => {
            return Err(outside(InvalidVerticalRate, &RATE_OF_CLIMB_M_S, r))
        }
        Vertical::PressureAltitudeRate(r) => {
            return Err(outside(
                InvalidVerticalRate,
                &SAMPLE_VERTICAL_RATE_FT_MIN,
                r,
            ))
        }
    };

    let (speed_m_s, horizontal, groundspeed) = match s.speed {
        Speed::Mach(m) if SAMPLE_MACH.contains(m) => (m * a, false, None),
        Speed::TrueAirspeed(v) if SAMPLE_TRUE_AIRSPEED_M_S.contains(v) => (v, false, None),
        Speed::CalibratedAirspeed(v) if SAMPLE_CALIBRATED_AIRSPEED_M_S.contains(v) => {
            let m = mach_from_cas(v, pressure_from_flight_level(fl));
            if !SAMPLE_MACH.contains(m) {
                return Err(bad(InvalidSpeed, "mach", m, "0..0.99 (from the CAS)"));
            }
            (m * a, false, None)
        }
        Speed::Ground(gs) if SAMPLE_GROUNDSPEED_M_S.contains(gs) => {
            let track = track.ok_or(bad(InvalidTrack, "track_deg", f64::NAN, "an angle"))?;
            let vh = match wind {
                Some(w) => horizontal_airspeed_m_s(gs, track, w.speed_m_s, w.from_deg),
                None => gs,
            };
            (vh, true, Some(gs))
        }
        Speed::Mach(m) => return Err(outside(InvalidSpeed, &SAMPLE_MACH, m)),
        Speed::TrueAirspeed(v) => return Err(outside(InvalidSpeed, &SAMPLE_TRUE_AIRSPEED_M_S, v)),
        Speed::CalibratedAirspeed(v) => {
            return Err(outside(InvalidSpeed, &SAMPLE_CALIBRATED_AIRSPEED_M_S, v))
        }
        Speed::Ground(v) => return Err(outside(InvalidSpeed, &SAMPLE_GROUNDSPEED_M_S, v)),
    };
    if speed_m_s > SAMPLE_TRUE_AIRSPEED_M_S.max {
        return Err(outside(InvalidSpeed, &SAMPLE_TRUE_AIRSPEED_M_S, speed_m_s));
    }
    if speed_m_s / a > SAMPLE_MACH.max {
        return Err(outside(InvalidSpeed, &SAMPLE_MACH, speed_m_s / a));
    }
    if speed_m_s < GROUND_SPEED_LIMIT_M_S && fl > GROUND_MAX_FLIGHT_LEVEL {
        return Err(bad(
            InvalidSpeed,
            "true_airspeed_m_s",
            speed_m_s,
            "50..350 above FL 150",
        ));
    }

    // Heading for Eq. (12): given, or from the track and the wind triangle.
    let heading = match (heading, track, wind) {
        (Some(h), _, _) => Some(h),
        (None, Some(tr), Some(w)) => {
            Some(heading_from_track(tr, speed_m_s, w.speed_m_s, w.from_deg))
        }
        _ => None,
    };
    // The sines and cosines of the wind's angle off the heading (Eq. 12 and the wind
    // triangle: `tailwind_m_s`, `ground_vector`), of the wind direction (the wind
    // vector) and of the latitude (gravity), taken together.
    let gravity_latitude_deg = latitude_deg.filter(|_| !constant_gravity);
    let (off_heading, from, latitude) = match (wind, heading) {
        (Some(w), Some(h)) => {
            let lat = gravity_latitude_deg.unwrap_or(0.0);
            let (sin, cos) = sin_cos_deg_each([h - w.from_deg, w.from_deg, lat, 0.0]);
            (
                Some((sin[0], cos[0])),
                Some((sin[1], cos[1])),
                gravity_latitude_deg.map(|_| (sin[2], cos[2])),
            )
        }
        _ => (None, None, gravity_latitude_deg.map(sin_cos_deg)),
    };
    let (tailwind, wind_east, wind_north, tailwind_heading) =
        match (wind, heading, off_heading, from) {
            (Some(w), Some(h), Some((_, cos_off)), Some((sin_from, cos_from))) => (
                -w.speed_m_s * cos_off,
                -w.speed_m_s * sin_from,
                -w.speed_m_s * cos_from,
                Some(h),
            ),
            _ => (0.0, 0.0, 0.0, None),
        };

    // Ground vector for the Eötvös term of Eq. (7): given, or from the wind triangle.
    let ground = match (groundspeed, track) {
        (Some(gs), Some(tr)) => Some((gs, tr)),
        _ => match (heading, wind, track) {
            (Some(h), Some(w), _) => off_heading.map(|(sin_off, cos_off)| {
                ground_vector_off_wind(speed_m_s, h, w.speed_m_s, sin_off, cos_off)
            }),
            (Some(h), None, _) => Some((speed_m_s, h)),
            (None, None, Some(tr)) => Some((speed_m_s, tr)),
            _ => None,
        },
    };
    let ground_track = match (latitude_deg, ground) {
        (Some(_), Some((gs, tr))) => Some(GroundTrack {
            groundspeed_m_s: gs,
            track_deg: tr,
        }),
        _ => None,
    };
    let gravity_m_s2 = match latitude {
        Some((sin_phi, cos_phi)) => gravity_at_flight_level_from_m_s2(sin_phi, cos_phi, fl),
        None => G_ISA_M_S2,
    };
    Ok(AirPoint {
        flight_level: fl,
        temperature,
        air_temperature_k: t,
        speed_of_sound_m_s: a,
        speed_m_s,
        horizontal,
        tailwind_m_s: tailwind,
        wind_east_m_s: wind_east,
        wind_north_m_s: wind_north,
        heading_deg: tailwind_heading,
        vertical,
        latitude_deg,
        ground_track,
        gravity_m_s2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::KNOT_M_S;
    use crate::kinematics::{ground_vector, tailwind_m_s};
    use crate::trajectory::input::Wind;

    #[test]
    fn speed_variants_agree() {
        let p = pressure_from_flight_level(350.0);
        let t = 218.0;
        let mach = 0.78;
        let tas = mach * speed_of_sound_m_s(t);
        let cas = crate::air_data::cas_from_mach_m_s(mach, p);
        let mut s = Sample::new(0.0, 350.0, Speed::Mach(mach));
        s.temperature = AirTemperature::Kelvin(t);
        let a = air_point(&s, true).unwrap();
        s.speed = Speed::TrueAirspeed(tas);
        let b = air_point(&s, true).unwrap();
        s.speed = Speed::CalibratedAirspeed(cas);
        let c = air_point(&s, true).unwrap();
        assert!((a.speed_m_s - tas).abs() < 1e-9 && (b.speed_m_s - tas).abs() < 1e-9);
        assert!((c.speed_m_s - tas).abs() < 1e-6);
        // Ground speed with a 40 m/s wind from 300° on a track of 80°: Eq. (14) gives back
        // the horizontal airspeed, and the derived heading gives the tail wind of Eq. (12).
        let heading = 75.0;
        let w = Wind {
            speed_m_s: 40.0,
            from_deg: 300.0,
        };
        let (gs, track) = ground_vector(tas, 1.0, heading, w.speed_m_s, w.from_deg);
        s.speed = Speed::Ground(gs);
        s.track_deg = Some(track);
        s.wind = Some(w);
        let g = air_point(&s, true).unwrap();
        assert!(g.horizontal && (g.speed_m_s - tas).abs() < 1e-9);
        let expected_tw = tailwind_m_s(heading, 40.0, 300.0);
        assert!(
            (g.tailwind_m_s - expected_tw).abs() < 1e-9,
            "{} {}",
            g.tailwind_m_s,
            expected_tw
        );
        assert!(expected_tw > 20.0);
        // Same heading recovered for an airspeed with a track and no heading.
        s.speed = Speed::Mach(mach);
        let h = air_point(&s, true).unwrap();
        assert!((h.tailwind_m_s - expected_tw).abs() < 1e-9);
    }

    #[test]
    fn impossible_values_are_named() {
        let base = Sample::new(0.0, 350.0, Speed::Mach(0.78));
        let bad = |f: &dyn Fn(&mut Sample)| {
            let mut s = base;
            f(&mut s);
            air_point(&s, true).unwrap_err().reason
        };
        assert_eq!(
            bad(&|s| s.flight_level = f64::NAN),
            BadData::InvalidAltitude
        );
        assert_eq!(
            bad(&|s| s.flight_level = 35_000.0),
            BadData::InvalidAltitude
        );
        assert_eq!(bad(&|s| s.speed = Speed::Mach(78.0)), BadData::InvalidSpeed);
        assert_eq!(bad(&|s| s.speed = Speed::Mach(0.05)), BadData::InvalidSpeed);
        assert_eq!(
            bad(&|s| s.speed = Speed::TrueAirspeed(450.0 * KNOT_M_S * 2.0)),
            BadData::InvalidSpeed
        );
        assert_eq!(
            bad(&|s| s.temperature = AirTemperature::Kelvin(-50.0)),
            BadData::InvalidTemperature
        );
        assert_eq!(
            bad(&|s| s.speed = Speed::Ground(230.0)),
            BadData::InvalidTrack
        );
        assert_eq!(
            bad(&|s| s.vertical = Vertical::RateOfClimb(f64::NAN)),
            BadData::InvalidVerticalRate
        );
        // The error names the field, its value and the range.
        let mut s = base;
        s.flight_level = 35_000.0;
        let e = air_point(&s, true).unwrap_err();
        assert_eq!(
            e.detail.to_string(),
            "flight_level=35000 (allowed -20..650)"
        );
        s = base;
        s.speed = Speed::Mach(78.0);
        let e = air_point(&s, true).unwrap_err();
        assert_eq!(e.detail.to_string(), "mach=78 (allowed 0..0.99)");
        // Slow near the ground is fine: taxiing.
        let mut taxi = base;
        taxi.flight_level = 3.0;
        taxi.speed = Speed::Mach(0.02);
        assert!(air_point(&taxi, true).is_ok());
    }
}
