//! Flight phases from altitude and vertical speed.
//!
//! The paper separates the clean configuration (above 3,000 ft, which it takes as FL 30,
//! Section 5.1 and Appendix D) from take-off, initial climb and approach (Section 8).
//! Within the clean part, a point is climbing or descending when its smoothed vertical
//! speed exceeds ±250 ft/min, and level ("cruise", which includes level-offs and holds)
//! otherwise. A point is on the ground when its airspeed is below 50 m/s (97 kt), which
//! no jet transport can fly at. Below FL 30 it is approach once the aircraft has been
//! above FL 30; before that, take-off/initial climb if the leg began on the ground or
//! the point climbs, approach if it descends (a record that starts on the approach). The
//! take-off roll below 50 m/s is found by the processor (it needs to see the lift-off).
use crate::constants::FOOT_M;
use crate::performance::CLEAN_CONFIGURATION_MIN_FL;
use serde::Serialize;

/// Vertical speed separating level flight from climb and descent: 250 ft/min, m/s.
pub const LEVEL_FLIGHT_RATE_M_S: f64 = 250.0 * FOOT_M / 60.0;
/// Airspeed below which a point is on the ground, m/s.
pub const GROUND_SPEED_LIMIT_M_S: f64 = 50.0;
/// Highest flight level at which a slow point is taken to be on the ground (the
/// highest airports are near FL 145); a slower point above it is bad data.
pub const GROUND_MAX_FLIGHT_LEVEL: f64 = 150.0;

named_enum! {
    /// The phase of one point.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
    #[serde(rename_all = "snake_case")]
    pub enum Phase {
        Ground => "ground",
        /// Take-off and initial climb below FL 30.
        TakeOff => "take_off",
        Climb => "climb",
        Cruise => "cruise",
        Descent => "descent",
        /// Approach and landing below FL 30.
        Approach => "approach",
        /// Not known (a point with bad data).
        Unknown => "unknown",
    }
}

impl Phase {
    pub fn index(self) -> usize {
        self as usize
    }

    /// Below FL 30 and airborne: where Section 8 applies.
    pub fn is_lto(self) -> bool {
        matches!(self, Phase::TakeOff | Phase::Approach)
    }
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What the part of a leg below FL 30, before any clean point, is.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
enum Leg {
    /// Not known yet: the record starts airborne below FL 30 in level flight.
    #[default]
    Unknown,
    Departure,
    Arrival,
}

/// Labels points in order; remembers whether the aircraft has been above FL 30 and
/// whether the low part of the leg is a departure or an arrival.
#[derive(Debug, Clone, Copy, Default)]
pub struct PhaseTracker {
    been_clean: bool,
    leg: Leg,
}

impl PhaseTracker {
    /// `true_airspeed_m_s` below the ground limit must already have been checked against
    /// `GROUND_MAX_FLIGHT_LEVEL` by the caller.
    pub fn classify(
        &mut self,
        flight_level: f64,
        true_airspeed_m_s: f64,
        rate_of_climb_m_s: f64,
    ) -> Phase {
        if true_airspeed_m_s < GROUND_SPEED_LIMIT_M_S {
            // A landing ends the flight: what flies next is a departure.
            self.been_clean = false;
            self.leg = Leg::Departure;
            return Phase::Ground;
        }
        if flight_level < CLEAN_CONFIGURATION_MIN_FL {
            if self.been_clean {
                return Phase::Approach;
            }
            if self.leg == Leg::Unknown {
                if rate_of_climb_m_s < -LEVEL_FLIGHT_RATE_M_S {
                    self.leg = Leg::Arrival;
                } else if rate_of_climb_m_s > LEVEL_FLIGHT_RATE_M_S {
                    self.leg = Leg::Departure;
                }
            }
            return if self.leg == Leg::Arrival {
                Phase::Approach
            } else {
                Phase::TakeOff
            };
        }
        self.been_clean = true;
        if rate_of_climb_m_s > LEVEL_FLIGHT_RATE_M_S {
            Phase::Climb
        } else if rate_of_climb_m_s < -LEVEL_FLIGHT_RATE_M_S {
            Phase::Descent
        } else {
            Phase::Cruise
        }
    }
}

/// Whether a rate of climb is a climb or a descent in the sense of the phases, m/s.
pub fn is_climbing(rate_of_climb_m_s: f64) -> bool {
    rate_of_climb_m_s > LEVEL_FLIGHT_RATE_M_S
}

pub fn is_descending(rate_of_climb_m_s: f64) -> bool {
    rate_of_climb_m_s < -LEVEL_FLIGHT_RATE_M_S
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flight_in_order() {
        let mut p = PhaseTracker::default();
        assert_eq!(p.classify(3.0, 5.0, 0.0), Phase::Ground);
        assert_eq!(p.classify(5.0, 80.0, 12.0), Phase::TakeOff);
        assert_eq!(p.classify(29.9, 90.0, 0.0), Phase::TakeOff);
        assert_eq!(p.classify(100.0, 150.0, 10.0), Phase::Climb);
        assert_eq!(p.classify(350.0, 230.0, 1.0), Phase::Cruise);
        assert_eq!(p.classify(300.0, 230.0, -1.5), Phase::Descent);
        assert_eq!(p.classify(20.0, 75.0, -3.0), Phase::Approach);
        assert_eq!(
            p.classify(20.0, 75.0, 5.0),
            Phase::Approach,
            "a go-around stays approach"
        );
        assert_eq!(p.classify(1.0, 20.0, 0.0), Phase::Ground);
        assert_eq!(p.classify(2.0, 80.0, 10.0), Phase::TakeOff, "second leg");
        assert!((LEVEL_FLIGHT_RATE_M_S - 1.27).abs() < 1e-3);
    }

    #[test]
    fn a_record_that_starts_low() {
        // Starting on the approach: descending below FL 30 with no clean point before.
        let mut p = PhaseTracker::default();
        assert_eq!(p.classify(25.0, 72.0, -3.5), Phase::Approach);
        assert_eq!(p.classify(20.0, 72.0, 0.0), Phase::Approach, "level-off");
        assert_eq!(p.classify(0.0, 40.0, 0.0), Phase::Ground);
        assert_eq!(p.classify(1.0, 75.0, 0.0), Phase::TakeOff, "next leg");
        // Starting in the initial climb, or level (undecided) then descending.
        let mut p = PhaseTracker::default();
        assert_eq!(p.classify(10.0, 80.0, 10.0), Phase::TakeOff);
        assert_eq!(p.classify(12.0, 80.0, -3.0), Phase::TakeOff);
        let mut p = PhaseTracker::default();
        assert_eq!(p.classify(20.0, 80.0, 0.5), Phase::TakeOff);
        assert_eq!(p.classify(19.0, 80.0, -3.0), Phase::Approach);
        assert!(is_climbing(1.3) && !is_climbing(1.2) && is_descending(-1.3));
    }
}
