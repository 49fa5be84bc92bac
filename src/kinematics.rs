//! Kinematics and wind: climb gradient, rate of climb from flight-level rate, and the
//! wind triangle in both directions.

use crate::constants::*;

/// Climb gradient from rate of climb and true airspeed, Eq. (4): (sin θ, cos θ).
///
/// Callers must ensure |dh/dt| < V (checked by the point evaluation).
#[inline]
pub fn climb_gradient(rate_of_climb_m_s: f64, true_airspeed_m_s: f64) -> (f64, f64) {
    let s = rate_of_climb_m_s / true_airspeed_m_s;
    (s, (1.0 - s * s).sqrt())
}

/// True rate of climb from the rate of change of flight level, Eq. (A16) (= Eq. 15):
/// dh/dt = 30.48 (g_ISA/g) (T/T_ISA) dFL/dt, m/s, with `flight_level_rate_per_s` in FL/s.
///
/// `gravity_m_s2` is the local g (use `G_ISA_M_S2` for the constant-g option).
#[inline]
pub fn rate_of_climb_from_flight_level_rate(
    flight_level_rate_per_s: f64,
    air_temperature_k: f64,
    isa_temperature_k: f64,
    gravity_m_s2: f64,
) -> f64 {
    100.0
        * FOOT_M
        * (G_ISA_M_S2 / gravity_m_s2)
        * (air_temperature_k / isa_temperature_k)
        * flight_level_rate_per_s
}

/// An angle brought into [0, 360) deg: exactly `x.rem_euclid(360.0)`, without its
/// division (a call to `fmod`) for the usual angle already in range.
#[inline]
pub fn degrees_0_360(x: f64) -> f64 {
    if (0.0..360.0).contains(&x) {
        x
    } else {
        x.rem_euclid(360.0)
    }
}

/// Ground speed and track from the aircraft's air vector and the wind, Eqs (10)–(11).
///
/// `wind_direction_deg` is where the wind blows *from* (meteorological convention),
/// which is what makes Eq. (12) give a head wind when it equals the heading.
/// Returns (V_G m/s, β_t deg in [0, 360)).
#[inline]
pub fn ground_vector(
    true_airspeed_m_s: f64,
    cos_climb: f64,
    heading_deg: f64,
    wind_speed_m_s: f64,
    wind_direction_deg: f64,
) -> (f64, f64) {
    let (sin_off, cos_off) = (heading_deg - wind_direction_deg).to_radians().sin_cos();
    ground_vector_off_wind(
        true_airspeed_m_s * cos_climb,
        heading_deg,
        wind_speed_m_s,
        sin_off,
        cos_off,
    )
}

/// `ground_vector` from the horizontal airspeed and the sine and cosine of the heading
/// minus the wind direction (for a caller that has them already, e.g. from Eq. 12).
#[inline(always)]
pub fn ground_vector_off_wind(
    horizontal_airspeed_m_s: f64,
    heading_deg: f64,
    wind_speed_m_s: f64,
    sin_off: f64,
    cos_off: f64,
) -> (f64, f64) {
    let v_h = horizontal_airspeed_m_s;
    let v_g = (v_h * v_h + wind_speed_m_s * wind_speed_m_s - 2.0 * v_h * wind_speed_m_s * cos_off)
        .max(0.0)
        .sqrt();
    if v_g == 0.0 {
        return (0.0, degrees_0_360(heading_deg));
    }
    let drift = (wind_speed_m_s / v_g * sin_off).clamp(-1.0, 1.0).asin();
    (v_g, degrees_0_360(heading_deg + drift.to_degrees()))
}

/// Horizontal airspeed V∞ cos θ from ground speed, track and wind, Eq. (14), m/s.
#[inline]
pub fn horizontal_airspeed_m_s(
    groundspeed_m_s: f64,
    track_deg: f64,
    wind_speed_m_s: f64,
    wind_direction_deg: f64,
) -> f64 {
    let angle = (track_deg - wind_direction_deg).to_radians();
    (groundspeed_m_s * groundspeed_m_s
        + wind_speed_m_s * wind_speed_m_s
        + 2.0 * groundspeed_m_s * wind_speed_m_s * angle.cos())
    .max(0.0)
    .sqrt()
}

/// Tail-wind component along the heading, Eq. (12): V_tw = −V_w cos(β_h − β_w), m/s.
#[inline]
pub fn tailwind_m_s(heading_deg: f64, wind_speed_m_s: f64, wind_direction_deg: f64) -> f64 {
    -wind_speed_m_s * (heading_deg - wind_direction_deg).to_radians().cos()
}

/// Wind speed and "from" direction from eastward (u) and northward (v) components.
pub fn wind_from_components(u_m_s: f64, v_m_s: f64) -> (f64, f64) {
    let speed = u_m_s.hypot(v_m_s);
    // The wind blows towards atan2(u, v); it comes from the opposite direction.
    let from = degrees_0_360(u_m_s.atan2(v_m_s).to_degrees() + 180.0);
    (speed, from)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn climb_gradient_basic() {
        let (s, c) = climb_gradient(10.0, 200.0);
        assert!((s - 0.05).abs() < 1e-15);
        assert!((c - (1.0f64 - 0.0025).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn eq15_coefficient() {
        // Eq. (15): (1/a_SL) dh/dt = 0.08957 (g_ISA/g)(T/T_ISA) dFL/dt.
        let r = rate_of_climb_from_flight_level_rate(1.0, 250.0, 250.0, G_ISA_M_S2);
        assert!((r / A_SL_ISA_M_S - 0.08957).abs() < 1e-5);
        // Warm air: a pressure level is higher, so a given dFL/dt means more dh/dt.
        let warm = rate_of_climb_from_flight_level_rate(1.0, 270.0, 250.0, G_ISA_M_S2);
        assert!((warm / r - 1.08).abs() < 1e-12);
    }

    #[test]
    fn wind_triangle_both_ways() {
        let (vg, track) = ground_vector(230.0, 1.0, 0.0, 30.0, 270.0);
        // Wind from the west on a northbound aircraft: drift to the east.
        assert!(track > 0.0 && track < 90.0);
        assert!((vg - (230.0f64.powi(2) + 900.0).sqrt()).abs() < 1e-9);
        let back = horizontal_airspeed_m_s(vg, track, 30.0, 270.0);
        assert!((back - 230.0).abs() < 1e-9);
        // Head wind: V_G = V − V_w; Eq. (12) gives −V_w.
        let (vg, _) = ground_vector(230.0, 1.0, 90.0, 40.0, 90.0);
        assert!((vg - 190.0).abs() < 1e-9);
        assert!((tailwind_m_s(90.0, 40.0, 90.0) + 40.0).abs() < 1e-12);
        assert!((tailwind_m_s(90.0, 40.0, 270.0) - 40.0).abs() < 1e-12);
    }

    #[test]
    fn degrees_0_360_is_rem_euclid() {
        let cases = [
            0.0,
            -0.0,
            1e-300,
            359.999_999_999_999_94,
            360.0,
            -360.0,
            720.5,
            -1e-300,
            -0.5,
            1e17,
            -1e17,
            180.0,
            f64::INFINITY,
            f64::NAN,
        ];
        for x in cases {
            assert_eq!(
                degrees_0_360(x).to_bits(),
                x.rem_euclid(360.0).to_bits(),
                "{x}"
            );
        }
    }

    #[test]
    fn components() {
        // u = +10 (towards east) means a wind from the west (270°).
        let (s, d) = wind_from_components(10.0, 0.0);
        assert!((s - 10.0).abs() < 1e-12 && (d - 270.0).abs() < 1e-9);
        let (_, d) = wind_from_components(0.0, -5.0);
        assert!(d.abs() < 1e-9 || (d - 360.0).abs() < 1e-9);
    }
}
