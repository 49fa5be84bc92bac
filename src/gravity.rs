//! Gravity: local g from latitude and height (Appendix A) and the Eötvös/Coriolis
//! correction for an aircraft moving over the rotating Earth (Eq. 7). Sines and cosines
//! of the latitude and track from `trig::sin_cos_deg`.

use crate::atmosphere::{geometric_from_geopotential_m, pressure_altitude_m};
use crate::constants::*;
use crate::lanes::GravityLanes;
use crate::trig::{sin_cos_deg, sin_cos_deg_lane};

/// Local geocentric radius of the sea-level ellipsoid at a latitude, Eq. (A4), m.
#[inline]
pub fn earth_radius_m(latitude_deg: f64) -> f64 {
    radius_from_cos(sin_cos_deg(latitude_deg).1)
}

/// `earth_radius_m` from cos φ (the functions below take sin φ and cos φ once).
#[inline(always)]
fn radius_from_cos(cos_phi: f64) -> f64 {
    let ratio_sq = (EARTH_POLAR_RADIUS_M / EARTH_EQUATORIAL_RADIUS_M).powi(2);
    EARTH_EQUATORIAL_RADIUS_M * (ratio_sq / (1.0 - (1.0 - ratio_sq) * cos_phi * cos_phi)).sqrt()
}

/// `sea_level_gravity_m_s2` from sin φ.
#[inline(always)]
fn sea_level_from_sin(sin_phi: f64) -> f64 {
    let s2 = sin_phi.powi(2);
    G_ISA_M_S2 * 0.997_316 * (1.0 + 0.001_931_85 * s2) / (1.0 - 0.006_694_38 * s2).sqrt()
}

/// Local gravity at a flight level from sin φ and cos φ, and the radius and geometric
/// height on the way (for the Eötvös term): `gravity_at_flight_level_m_s2`'s operations
/// with each sine and cosine taken once.
#[inline(always)]
fn gravity_radius_height(sin_phi: f64, cos_phi: f64, flight_level: f64) -> (f64, f64, f64) {
    let r = radius_from_cos(cos_phi);
    let h = geometric_from_geopotential_m(pressure_altitude_m(flight_level), r);
    let ratio = r / (r + h);
    (sea_level_from_sin(sin_phi) * ratio * ratio, r, h)
}

/// Sea-level gravity from the International Gravity Formula, Eq. (A5), m/s².
#[inline]
pub fn sea_level_gravity_m_s2(latitude_deg: f64) -> f64 {
    sea_level_from_sin(sin_cos_deg(latitude_deg).0)
}

/// Local gravity g at a latitude and geometric height, Eqs (A2)–(A5), m/s².
///
/// Uses the exact inverse-square form of Eq. (A3), r²/(r + h)².
#[inline]
pub fn gravity_m_s2(latitude_deg: f64, geometric_height_m: f64) -> f64 {
    let r = earth_radius_m(latitude_deg);
    let ratio = r / (r + geometric_height_m);
    sea_level_gravity_m_s2(latitude_deg) * ratio * ratio
}

/// Geometric height of a flight level at a latitude: the pressure altitude (Eqs 50–51)
/// as a geopotential height, converted with the local radius (A8, A4), m.
#[inline]
pub fn geometric_height_at_flight_level_m(latitude_deg: f64, flight_level: f64) -> f64 {
    geometric_from_geopotential_m(
        pressure_altitude_m(flight_level),
        earth_radius_m(latitude_deg),
    )
}

/// Local gravity g at a latitude and flight level, Eqs (A2)–(A5) at the geometric
/// height of A8, m/s². The one local-gravity function of the point model and the
/// trajectory.
#[inline]
pub fn gravity_at_flight_level_m_s2(latitude_deg: f64, flight_level: f64) -> f64 {
    let (sin_phi, cos_phi) = sin_cos_deg(latitude_deg);
    gravity_at_flight_level_from_m_s2(sin_phi, cos_phi, flight_level)
}

/// [`gravity_at_flight_level_m_s2`] from sin φ and cos φ of the latitude (for a caller
/// that takes them with other angles, `trig::sin_cos_deg_each`), bit for bit.
#[inline]
pub fn gravity_at_flight_level_from_m_s2(sin_phi: f64, cos_phi: f64, flight_level: f64) -> f64 {
    gravity_radius_height(sin_phi, cos_phi, flight_level).0
}

/// The net vertical acceleration g_n of Eqs (8)–(9) at a latitude and flight level:
/// local g, with the Eötvös term of Eq. (7) when a ground speed and track (degrees)
/// are given, m/s².
#[inline]
pub fn vertical_acceleration_m_s2(
    latitude_deg: f64,
    flight_level: f64,
    ground_track: Option<(f64, f64)>,
) -> f64 {
    let (sin_phi, cos_phi) = sin_cos_deg(latitude_deg);
    let (g, r, h) = gravity_radius_height(sin_phi, cos_phi, flight_level);
    match ground_track {
        // `net_gravity_m_s2`'s operations, with cos φ and r already known.
        Some((groundspeed_m_s, track_deg)) => {
            g - 2.0 * EARTH_ROTATION_RAD_S * groundspeed_m_s * sin_cos_deg(track_deg).0 * cos_phi
                - groundspeed_m_s * groundspeed_m_s / (r + h)
        }
        None => g,
    }
}

/// [`vertical_acceleration_m_s2`] of N points at once, bit for bit, for the
/// processor's vector lanes (the whole-flight integration computes g_n for the states
/// of a window together): lane k at `latitude_deg[k]` and `flight_level[k]`, with the
/// Eötvös term of ground speed `groundspeed_m_s[k]` and track `track_deg[k]` (a ground
/// speed and track of zero make that term exactly zero, as no ground track does);
/// (g_SL)_ISA where `local[k]` is false. Every angle must be finite (a checked
/// state's); a lane with an angle beyond 1e15° takes the one-point function.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
pub fn vertical_acceleration_lanes<const N: usize>(lanes: &GravityLanes<N>, out: &mut [f64; N]) {
    let mut far = false;
    for k in 0..N {
        let (lat, track) = (lanes.latitude_deg[k], lanes.track_deg[k]);
        let (sin_phi, cos_phi) = sin_cos_deg_lane(lat);
        let (g, r, h) = gravity_radius_height(sin_phi, cos_phi, lanes.flight_level[k]);
        let v = lanes.groundspeed_m_s[k];
        let net = g
            - 2.0 * EARTH_ROTATION_RAD_S * v * sin_cos_deg_lane(track).0 * cos_phi
            - v * v / (r + h);
        out[k] = if lanes.local[k] { net } else { G_ISA_M_S2 };
        // (False for NaN too.)
        let reduced = (lat.abs() < 1e15) & (track.abs() < 1e15);
        far |= !reduced;
    }
    if far {
        for k in 0..N {
            if lanes.local[k] {
                out[k] = vertical_acceleration_m_s2(
                    lanes.latitude_deg[k],
                    lanes.flight_level[k],
                    Some((lanes.groundspeed_m_s[k], lanes.track_deg[k])),
                );
            }
        }
    }
}

/// Net vertical acceleration g_n including the Eötvös effect, Eq. (7), m/s².
///
/// `track_deg` is the ground track β_t from true North; eastward flight (β_t = 90°)
/// reduces g_n, and every ground speed adds a centrifugal −V_G²/(r + h).
pub fn net_gravity_m_s2(
    gravity_m_s2: f64,
    latitude_deg: f64,
    geometric_height_m: f64,
    groundspeed_m_s: f64,
    track_deg: f64,
) -> f64 {
    let r = earth_radius_m(latitude_deg);
    gravity_m_s2
        - 2.0
            * EARTH_ROTATION_RAD_S
            * groundspeed_m_s
            * sin_cos_deg(track_deg).0
            * sin_cos_deg(latitude_deg).1
        - groundspeed_m_s * groundspeed_m_s / (r + geometric_height_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level_gravity_equator_and_pole() {
        // Somigliana: 9.7803 m/s² at the equator, 9.8322 m/s² at the poles.
        assert!((sea_level_gravity_m_s2(0.0) - 9.78033).abs() < 1e-4);
        assert!((sea_level_gravity_m_s2(90.0) - 9.83219).abs() < 2e-4);
        // Paper: +0.25 % at the poles relative to (g_SL)_ISA.
        let pole = sea_level_gravity_m_s2(90.0) / G_ISA_M_S2 - 1.0;
        assert!((pole - 0.0026).abs() < 3e-4);
    }

    #[test]
    fn radius_at_equator_and_pole() {
        assert!((earth_radius_m(0.0) - EARTH_EQUATORIAL_RADIUS_M).abs() < 1e-6);
        assert!((earth_radius_m(90.0) - EARTH_POLAR_RADIUS_M).abs() < 1e-3);
    }

    #[test]
    fn altitude_reduces_gravity_by_about_half_a_percent_at_15_km() {
        let g = gravity_m_s2(0.0, 15_000.0) / G_ISA_M_S2 - 1.0;
        // Paper: -0.75 % at 15,000 m at the equator.
        assert!((g + 0.0074).abs() < 5e-4, "{g}");
    }

    #[test]
    fn lanes_give_the_bits_of_the_one_point_functions() {
        // Latitudes, flight levels, ground speeds and tracks across the accepted ranges
        // (and the edges, the quadrant boundaries, ±0): the lane versions against
        // `trig::sin_cos_deg` and `vertical_acceleration_m_s2`, bit for bit.
        let mut uniform = crate::test_rng::uniform(0x2545_f491_4f6c_dd1du64);
        let mut angles = vec![0.0, -0.0, 90.0, -90.0, 180.0, 270.0, 360.0, 720.0, -360.0];
        for k in -16..=16 {
            let edge = 45.0 * k as f64;
            angles.push(edge);
            angles.push(f64::from_bits(edge.to_bits() + 1));
            angles.push(f64::from_bits(edge.to_bits().max(1) - 1));
        }
        for _ in 0..100_000 {
            angles.push(-360.0 + 1080.0 * uniform());
        }
        for &d in &angles {
            let (s, c) = sin_cos_deg_lane(d);
            let (ls, lc) = sin_cos_deg(d);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (ls.to_bits(), lc.to_bits()),
                "{d}"
            );
        }
        let mut lanes = GravityLanes::<16>::zeroed();
        let mut out = [0.0; 16];
        for round in 0..5_000 {
            let mut expected = [0.0; 16];
            for k in 0..16 {
                let lat = if round == 0 {
                    angles[k] / 8.0
                } else {
                    -90.0 + 180.0 * uniform()
                };
                let fl = -20.0 + 670.0 * uniform();
                let track = (uniform() < 0.8)
                    .then(|| (600.0 * uniform(), angles[(round * 16 + k) % angles.len()]));
                let local = uniform() < 0.9;
                lanes.latitude_deg[k] = lat;
                lanes.flight_level[k] = fl;
                (lanes.groundspeed_m_s[k], lanes.track_deg[k]) = track.unwrap_or((0.0, 0.0));
                lanes.local[k] = local;
                expected[k] = if local {
                    vertical_acceleration_m_s2(lat, fl, track)
                } else {
                    G_ISA_M_S2
                };
            }
            vertical_acceleration_lanes(&lanes, &mut out);
            for k in 0..16 {
                assert_eq!(out[k].to_bits(), expected[k].to_bits(), "{round} {k}");
            }
        }
    }

    #[test]
    fn eotvos_matches_footnote_7() {
        // Footnote 7: ±0.035 m/s² at the equator, FL360, M0.85 east or west in ISA.
        let v = 0.85 * 295.07;
        let h = 10_973.0;
        let g = gravity_m_s2(0.0, h);
        let east = net_gravity_m_s2(g, 0.0, h, v, 90.0) - g;
        let west = net_gravity_m_s2(g, 0.0, h, v, 270.0) - g;
        let centrifugal = -v * v / (earth_radius_m(0.0) + h);
        assert!(((east - centrifugal) + 0.0366).abs() < 2e-3, "{east}");
        assert!(((west - centrifugal) - 0.0366).abs() < 2e-3, "{west}");
        // Paper: about -0.01 m/s² from flight speed alone.
        assert!((centrifugal + 0.0098).abs() < 1e-3);
    }
}
