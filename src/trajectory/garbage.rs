//! Rows no aircraft can fly: bad data by default, bridged and counted, never computed.
//!
//! - `altitude_burst`: the altitude leaves the last trusted one faster than any
//!   transport climbs or descends (`MAX_VERTICAL_RATE_FT_MIN`) by more than
//!   `BURST_MIN_STEP_FL`; the rows that stay within `BURST_MIN_STEP_FL` of the burst
//!   (however many, values repeated or not) are part of it, until a row comes back
//!   within reach of the trusted altitude (ADS-B exports have bursts of 1–5 rows at
//!   27,000–35,000 ft among surface rows, and tails of minutes at a garbage altitude).
//!   A burst that has not come back after `BURST_MAX_S` is taken as the record (the
//!   trusted altitude was the wrong one, e.g. the record started with garbage).
//! - `above_ceiling`: above the type's maximum operating altitude (FL)MO by more than
//!   `CEILING_MARGIN_FL`.
//! - `below_minimum_speed`: airborne (50 m/s or more) but so slow that the wing would
//!   need a lift coefficient above `MAX_LIFT_COEFFICIENT` at the lowest mass the
//!   processor allows (0.3 MTOM): far beyond the manoeuvre boundary (Eq. 47) and any
//!   high-lift configuration. With a ground speed and no wind, `UNKNOWN_WIND_M_S` of head
//!   wind is allowed for.
//!
//! Small spikes (300 ft, 15 m/s) are the spike test's (`spike`).

use super::air::AirPoint;
use super::phases::GROUND_SPEED_LIMIT_M_S;
use super::process::MASS_FLOOR_FRACTION;
use super::status::{BadData, BadPoint, Context, Detail};
use crate::aircraft::Aircraft;
use crate::atmosphere::pressure_from_flight_level;
use crate::constants::{GAMMA, G_ISA_M_S2};
use crate::ranges::{FLIGHT_LEVEL, SAMPLE_TRUE_AIRSPEED_M_S};

/// Fastest climb or descent any transport flies, ft/min (emergency descents reach
/// about 6,000–8,000 ft/min).
pub const MAX_VERTICAL_RATE_FT_MIN: f64 = 12_000.0;
/// Smallest altitude step that can start a burst, flight levels (2,000 ft): smaller
/// ones are left to the spike test.
pub const BURST_MIN_STEP_FL: f64 = 20.0;
/// Longest a burst can last, s; then its altitude is trusted.
pub const BURST_MAX_S: f64 = 600.0;
/// How far above (FL)MO an altitude can be, flight levels.
pub const CEILING_MARGIN_FL: f64 = 20.0;
/// Highest lift coefficient any transport reaches (flaps and slats fully out are
/// about 2.5–2.8; the clean (C_L)max about 1.5).
pub const MAX_LIFT_COEFFICIENT: f64 = 3.0;
/// Head wind allowed for when only a ground speed is known, m/s.
pub const UNKNOWN_WIND_M_S: f64 = 50.0;

/// The altitude burst test: the last trusted altitude and the burst under way.
#[derive(Debug, Default)]
pub(super) struct BurstTest {
    /// Time, s, and flight level of the last trusted altitude.
    trusted: Option<(f64, f64)>,
    /// When the burst under way started, s, and its latest flight level.
    since_s: Option<f64>,
    burst_level: f64,
}

impl BurstTest {
    /// Judges a row with a valid time and altitude; a burst row does not move the
    /// trusted altitude.
    pub fn check(&mut self, t: f64, flight_level: f64) -> Option<BadPoint> {
        let Some((t0, fl0)) = self.trusted else {
            self.trusted = Some((t, flight_level));
            return None;
        };
        let dt = t - t0;
        let step = (flight_level - fl0).abs();
        let reach = BURST_MIN_STEP_FL.max(MAX_VERTICAL_RATE_FT_MIN / 6000.0 * dt);
        let in_burst = match self.since_s {
            // Still at the burst's level: part of it, however near the trusted
            // altitude's reach has grown.
            Some(s) if t - s <= BURST_MAX_S => {
                (flight_level - self.burst_level).abs() <= BURST_MIN_STEP_FL || step > reach
            }
            Some(_) => false,
            None => dt > 0.0 && step > reach,
        };
        if in_burst {
            self.since_s.get_or_insert(t);
            self.burst_level = flight_level;
            return Some(BadPoint {
                reason: BadData::AltitudeBurst,
                detail: Detail {
                    field: "flight_level",
                    value: flight_level,
                    context: Context::Burst {
                        from: fl0,
                        dt_s: dt,
                    },
                },
            });
        }
        self.since_s = None;
        self.trusted = Some((t, flight_level));
        None
    }
}

/// Spacing of the flight levels at which `SpeedFloor` keeps a bound of the minimum
/// Mach number.
const FLOOR_GRID_FL: f64 = 50.0;
/// Grid levels 0, 50, …, 700: above the highest accepted flight level.
const FLOOR_GRID_LEVELS: usize = 15;
/// How much below the grid level's pressure the bound is held, relative: far more than
/// the few units in the last place by which the computed pressure may fail to decrease
/// with the flight level.
const FLOOR_PRESSURE_MARGIN: f64 = 1e-9;

/// The type's altitude and speed limits: above the ceiling, or below any flight speed.
/// The minimum speed needs the static pressure of the point (an ln and an exp); a
/// point is first judged against a bound of it, the minimum Mach number at the pressure
/// of the next grid level above (a lower pressure: a higher minimum), and the pressure
/// is found only for a point slower than that bound. Every operation on the way is
/// monotonic in the pressure, so a point above the bound is above the minimum itself:
/// the same verdicts, and the same values in their details, as with the pressure of
/// every point.
#[derive(Debug, Clone)]
pub(super) struct SpeedFloor {
    ceiling_fl: f64,
    /// Bounds of the minimum Mach number, at grid level k the one at the pressure of
    /// level k · `FLOOR_GRID_FL`, less `FLOOR_PRESSURE_MARGIN`.
    min_mach_bound: [f64; FLOOR_GRID_LEVELS],
}

impl SpeedFloor {
    pub fn new(aircraft: &Aircraft) -> Self {
        let mut min_mach_bound = [0.0; FLOOR_GRID_LEVELS];
        for (k, b) in min_mach_bound.iter_mut().enumerate() {
            let p = pressure_from_flight_level(k as f64 * FLOOR_GRID_FL);
            *b = Self::min_mach(aircraft, p * (1.0 - FLOOR_PRESSURE_MARGIN));
        }
        SpeedFloor {
            ceiling_fl: aircraft.record.fl_mo + CEILING_MARGIN_FL,
            min_mach_bound,
        }
    }

    /// C_L = m g / (γ/2 · p · M² · S) at the lightest mass: the slowest flight Mach
    /// number at `static_pressure_pa`.
    fn min_mach(aircraft: &Aircraft, static_pressure_pa: f64) -> f64 {
        let mass_kg = MASS_FLOOR_FRACTION * aircraft.mtom_kg;
        let q_per_mach2 = 0.5 * GAMMA * static_pressure_pa;
        (mass_kg * G_ISA_M_S2 / (q_per_mach2 * aircraft.record.wing_area_m2 * MAX_LIFT_COEFFICIENT))
            .sqrt()
    }

    /// The bad point for a state above the ceiling or below the minimum speed.
    pub fn check(&self, aircraft: &Aircraft, a: &AirPoint, unknown_wind: bool) -> Option<BadPoint> {
        let ceiling = self.ceiling_fl;
        if a.flight_level > ceiling {
            return Some(BadPoint {
                reason: BadData::AboveCeiling,
                detail: Detail {
                    field: "flight_level",
                    value: a.flight_level,
                    context: Context::Range(FLIGHT_LEVEL.min, ceiling),
                },
            });
        }
        if a.speed_m_s < GROUND_SPEED_LIMIT_M_S {
            return None;
        }
        let sound = a.speed_of_sound_m_s;
        let allowance = if a.horizontal && unknown_wind {
            UNKNOWN_WIND_M_S
        } else {
            0.0
        };
        // A grid level above the point, the next one above the level below it (level 0
        // below FL 0; a checked flight level is at most FL 650, below the last level:
        // anything else takes the pressure itself).
        let level = (a.flight_level + FLOOR_GRID_FL) / FLOOR_GRID_FL;
        if let Some(&bound) = self.min_mach_bound.get(level as usize) {
            if a.speed_m_s >= bound * sound - allowance {
                return None;
            }
        }
        let min_mach = Self::min_mach(aircraft, pressure_from_flight_level(a.flight_level));
        let min_speed = min_mach * sound - allowance;
        if a.speed_m_s < min_speed {
            let field = if a.horizontal {
                "horizontal_speed_m_s"
            } else {
                "true_airspeed_m_s"
            };
            return Some(BadPoint {
                reason: BadData::BelowMinimumSpeed,
                detail: Detail {
                    field,
                    value: a.speed_m_s,
                    context: Context::Range(min_speed, SAMPLE_TRUE_AIRSPEED_M_S.max),
                },
            });
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `SpeedFloor::check` written out with the pressure of every point.
    fn check_with_the_pressure(ac: &Aircraft, a: &AirPoint, unknown_wind: bool) -> Option<BadData> {
        if a.flight_level > ac.record.fl_mo + CEILING_MARGIN_FL {
            return Some(BadData::AboveCeiling);
        }
        let p = pressure_from_flight_level(a.flight_level);
        let weight_n = MASS_FLOOR_FRACTION * ac.mtom_kg * G_ISA_M_S2;
        let min_mach =
            (weight_n / (0.5 * GAMMA * p * ac.record.wing_area_m2 * MAX_LIFT_COEFFICIENT)).sqrt();
        let allowance = if a.horizontal && unknown_wind {
            UNKNOWN_WIND_M_S
        } else {
            0.0
        };
        let min_speed =
            min_mach * crate::atmosphere::speed_of_sound_m_s(a.air_temperature_k) - allowance;
        (a.speed_m_s >= GROUND_SPEED_LIMIT_M_S && a.speed_m_s < min_speed)
            .then_some(BadData::BelowMinimumSpeed)
    }

    #[test]
    fn the_speed_floor_judges_as_the_pressure_of_every_point() {
        // Every type, levels across the accepted range, speeds around the type's minimum
        // (just below, at, just above it, and random near it), with and without the
        // head-wind allowance: the bound of the grid level decides only points it can
        // decide, and the verdicts are those of the pressure itself.
        use crate::trajectory::input::{Sample, Speed};
        let mut uniform = crate::test_rng::uniform(0x2545_f491_4f6c_dd1du64);
        let (mut slow, mut judged) = (0, 0);
        for ac in crate::aircraft::AircraftDatabase::embedded().iter() {
            let floor = SpeedFloor::new(ac);
            for _ in 0..400 {
                let fl = -20.0 + 670.0 * uniform();
                let mut s = Sample::new(0.0, fl, Speed::Mach(0.5));
                s.temperature =
                    crate::performance::AirTemperature::Kelvin(190.0 + 120.0 * uniform());
                let Ok(mut a) = crate::trajectory::air::air_point(&s, true) else {
                    continue;
                };
                a.horizontal = uniform() < 0.3;
                let unknown_wind = uniform() < 0.5;
                let mut a0 = a;
                a0.speed_m_s = 300.0;
                let min_speed = match floor.check(ac, &a0, unknown_wind) {
                    Some(b) if b.reason == BadData::AboveCeiling => {
                        assert_eq!(
                            check_with_the_pressure(ac, &a, unknown_wind),
                            Some(b.reason)
                        );
                        continue;
                    }
                    _ => {
                        a0.speed_m_s = GROUND_SPEED_LIMIT_M_S;
                        match floor.check(ac, &a0, unknown_wind) {
                            Some(BadPoint {
                                detail:
                                    Detail {
                                        context: Context::Range(m, _),
                                        ..
                                    },
                                ..
                            }) => m,
                            _ => GROUND_SPEED_LIMIT_M_S + 20.0 * uniform(),
                        }
                    }
                };
                let near = [
                    min_speed,
                    f64::from_bits(min_speed.to_bits() - 1),
                    f64::from_bits(min_speed.to_bits() + 1),
                    min_speed * (0.97 + 0.06 * uniform()),
                    min_speed * (1.0 + 0.3 * uniform()),
                ];
                for v in near {
                    a.speed_m_s = v;
                    let got = floor.check(ac, &a, unknown_wind);
                    assert_eq!(
                        got.map(|b| b.reason),
                        check_with_the_pressure(ac, &a, unknown_wind),
                        "{} FL {fl} {v}",
                        ac.icao()
                    );
                    slow += got.is_some() as usize;
                    judged += 1;
                }
            }
        }
        // Both verdicts are well represented (below FL 200 or so every type's minimum is
        // under the 50 m/s of the ground test).
        assert!(slow > 2000 && judged - slow > 2000, "{slow} of {judged}");
    }

    #[test]
    fn bursts_of_any_length_leave_and_return() {
        for len in 1..=10 {
            let mut b = BurstTest::default();
            assert!(b.check(0.0, -1.0).is_none());
            for k in 1..=len {
                let v = if k % 2 == 0 { 330.0 } else { 350.0 };
                let bad = b.check(k as f64, v).expect("burst row");
                assert_eq!(bad.reason, BadData::AltitudeBurst);
            }
            assert!(b.check(len as f64 + 1.0, -1.25).is_none(), "back at {len}");
        }
        // A steady climb at 3,000 ft/min, and a level change across a 10-min gap, are
        // flight.
        let mut b = BurstTest::default();
        for k in 0..100 {
            assert!(b.check(k as f64, 50.0 * k as f64 / 60.0).is_none());
        }
        assert!(b.check(700.0, 350.0).is_none());
        // A burst that does not come back is taken as the record after BURST_MAX_S.
        let mut b = BurstTest::default();
        b.check(0.0, 350.0);
        let mut t = 1.0;
        while t <= BURST_MAX_S {
            assert!(b.check(t, 0.0).is_some(), "{t}");
            t += 1.0;
        }
        assert!(b.check(t + 1.0, 0.0).is_none());
    }
}
