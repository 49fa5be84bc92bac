//! The streaming pipeline: checks and air state per point, spike filter, smoothed
//! derivatives, phase, point model, envelope check and mass integration.
//!
//! Stages, each looking half a smoothing window ahead of the previous one: the spike
//! test (on the raw values of the neighbours), the rate of climb (on the points that
//! passed it), dV/dt and the wind rate (on the true airspeeds, which for a ground-speed
//! input need the rate of climb), then the phase and the integration. The processor
//! therefore holds about two windows of points (plus any run of bridged points waiting
//! for the next good one, at most `MAX_PENDING_POINTS`, and a take-off roll waiting for
//! its lift-off), whatever the length of the record; results come out in input order.
//! The newest `MAX_FORWARD_GLITCH_ROWS` accepted points are not trusted until later ones
//! arrive, so that a short run of rows stamped ahead cannot make the points before it
//! look complete, and can still be taken out when the record comes back.

use super::air::{air_point, AirPoint};
use super::input::{Sample, Vertical};
use super::phases::{is_climbing, is_descending, Phase, PhaseTracker, GROUND_SPEED_LIMIT_M_S};
use super::smoothing::{
    median, robust_line_at_centre, robust_line_through, window_weight, LineFit, RobustLine,
};
use super::status::{lto_token, BadData, BadPoint, Context, Detail, Status, StatusKind};
use super::summary::{Summary, Totals};
use crate::aircraft::Aircraft;
use crate::atmosphere::{isa_temperature_k, speed_of_sound_m_s};
use crate::error::ModelError;
use crate::flags::LimitFlags;
use crate::integration::integrate_mass;
use crate::kinematics::rate_of_climb_from_flight_level_rate;
use crate::limits::check_state;
use crate::lto::{mode_fuel_flow_kg_s, mode_thrust_n, LtoMode, APPROACH, CLIMB_OUT, TAKE_OFF};
use crate::performance::{
    evaluate, FlightState, ModelOptions, PointResult, CLEAN_CONFIGURATION_MIN_FL,
};
use std::collections::VecDeque;

/// Default smoothing window, s (centred, ±15 s): chosen on the sample flight's noisy
/// 1 Hz record, see docs/flight.md.
pub const DEFAULT_SMOOTHING_WINDOW_S: f64 = 30.0;
/// Spike thresholds: distance from the robust local line through the neighbours.
pub const SPIKE_FLIGHT_LEVEL: f64 = 3.0;
pub const SPIKE_SPEED_M_S: f64 = 15.0;
/// Fewest neighbours on each side for the two-sided spike test (the line through the
/// pairs across the point).
const SPIKE_MIN_PER_SIDE: usize = 2;
/// With fewer on one side (the ends of a record, next to a gap), fewest on the other
/// for the one-sided test: the robust line through all the neighbours, extrapolated to
/// the point. With fewer still the point is not tested (`spike_unchecked`).
const SPIKE_MIN_ONE_SIDE: usize = 4;
/// Smallest half-width of the spike test's window, s (the default smoothing window's):
/// a spike is a property of the record, not of the smoothing, so a narrow window (or
/// none, `--smoothing-s 0`) does not switch the test off.
pub const SPIKE_MIN_HALF_WINDOW_S: f64 = 0.5 * DEFAULT_SMOOTHING_WINDOW_S;
/// The spike test's window is also at least this many typical sampling intervals each
/// side (the median of the latest `TYPICAL_INTERVALS`, as for gaps), up to
/// `SPIKE_MAX_HALF_WINDOW_S`: a record sampled regularly at any rate then has
/// `SPIKE_MIN_ONE_SIDE` neighbours on each side, enough for the two-sided test with
/// rows missing and for the one-sided test at its ends; the half interval allows for
/// jittery times. At 1 Hz the ±15 s are wider; every 10 s the window is ±45 s, every
/// 60 s ±270 s. (With ±15 s only, a record sampled more coarsely than every 7.5 s had
/// no row tested.)
pub const SPIKE_WINDOW_INTERVALS: f64 = 4.5;
/// Widest the sampling makes the spike window, s: a line through the neighbours over
/// more than ±5 min of flight says little about one point. A record sampled every 75 s
/// to 2.5 min is tested in its middle (2 neighbours each side) but not in its first and
/// last two points (fewer than 4 on one side); one sampled more coarsely is not tested
/// (`spike_unchecked`).
pub const SPIKE_MAX_HALF_WINDOW_S: f64 = 300.0;
/// A point is a spike when it is farther from the line than the threshold
/// (`SPIKE_FLIGHT_LEVEL`, `SPIKE_SPEED_M_S`) and than this many times the neighbours'
/// median distance from the same line (`spike_allowance`). Neighbours on a line (1 Hz,
/// cruise) are at 0 and the threshold applies; a bend between coarse samples that the
/// line cuts puts the point at the bend up to 3 times the neighbours' median distance
/// off (a corner with 2 neighbours each side; 2 to 2.5 with 3 to 8, 1.3 to 1.7 for a
/// steady curve), so 5 leaves room for the noise.
pub const SPIKE_SCATTER_FACTOR: f64 = 5.0;
/// Most neighbours used on each side (the nearest), to keep the pairwise slopes cheap
/// with long windows.
const SPIKE_MAX_PER_SIDE: usize = 8;
/// Longest RK4 step in the mass integration; longer intervals are split, s.
pub const MAX_INTEGRATION_STEP_S: f64 = 60.0;
/// An integration interval longer than this gets `long_interval` and is counted, s.
pub const LONG_INTERVAL_S: f64 = 300.0;
/// Lowest mass the integration goes to, as a fraction of MTOM: far below any
/// aircraft's empty mass (an A320's is about 0.54), so reaching it means the initial
/// mass or the record is wrong.
pub const MASS_FLOOR_FRACTION: f64 = 0.3;
/// Highest initial mass accepted, as a fraction of MTOM (the point model's limit).
pub const MAX_INITIAL_MASS_FRACTION: f64 = 1.5;
/// Smoothed dV/dt on the ground above which a point may be the take-off roll (taxiing
/// stays well below; jet take-off rolls accelerate at 1.5–3 m/s²), m/s².
pub const ROLL_MIN_ACCELERATION_M_S2: f64 = 1.0;
/// Half-width of the window for the roll's acceleration (at most the smoothing
/// window's), s.
const ROLL_HALF_WINDOW_S: f64 = 5.0;
/// Longest stretch of accelerating ground points held while waiting for the lift-off;
/// longer, and they are taxi, s.
const ROLL_MAX_S: f64 = 90.0;
/// An interval is a gap (status `after_gap`) when it is longer than the smoothing
/// window, than this many typical sampling intervals and than `GAP_MIN_S`: at 1 Hz more
/// than two rows missing, and a record sampled every 10 s or 60 s is not one gap after
/// another.
pub const GAP_INTERVAL_FACTOR: f64 = 3.0;
/// Shortest interval that can be a gap, s.
pub const GAP_MIN_S: f64 = 1.0;
/// The typical sampling interval is the median of this many latest intervals between
/// accepted points (it follows a change of sampling rate after half as many).
pub const TYPICAL_INTERVALS: usize = 15;
/// Longest run of consecutive rows stamped ahead that is recognised as a time glitch
/// when the record comes back to its time base; a longer run is taken as the time (a
/// jump forward), and the rows after it are `time_not_monotonic` until the time passes
/// theirs. The processor holds this many accepted points untrusted.
pub const MAX_FORWARD_GLITCH_ROWS: usize = 4;
/// Most bridged points held for the next good point; a longer run of bad rows keeps the
/// mass of the last good point instead of an interpolated one (bounded memory).
pub const MAX_PENDING_POINTS: usize = 4096;

/// What to do with a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryOptions {
    pub model: ModelOptions,
    /// Width of the centred local-regression window for the derivatives, s.
    pub smoothing_window_s: f64,
    /// Section 8 below FL 30 (take-off, climb-out, approach), and the missing parts of
    /// the LTO cycle added with the ICAO times.
    pub lto: bool,
    /// Exclude points outside the relaxed envelope (footnote 12) from the integration.
    pub filter_envelope: bool,
    /// Burn the ICAO idle fuel flow (Table 1, sea-level static) on the ground.
    pub taxi_fuel: bool,
}

impl Default for TrajectoryOptions {
    fn default() -> Self {
        TrajectoryOptions {
            model: ModelOptions::default(),
            smoothing_window_s: DEFAULT_SMOOTHING_WINDOW_S,
            lto: false,
            filter_envelope: false,
            taxi_fuel: false,
        }
    }
}

/// The result for one input point. NaN where a quantity does not apply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointOutput {
    pub time_s: f64,
    pub flight_level: f64,
    pub air_temperature_k: f64,
    pub mach: f64,
    pub true_airspeed_m_s: f64,
    pub rate_of_climb_m_s: f64,
    pub true_airspeed_rate_m_s2: f64,
    pub tailwind_m_s: f64,
    pub tailwind_rate_m_s2: f64,
    pub lift_coefficient: f64,
    pub drag_coefficient: f64,
    pub lift_to_drag: f64,
    pub thrust_n: f64,
    /// In-service η_o (Eq. 66), the value consistent with the fuel flow by Eq. (1).
    pub overall_efficiency: f64,
    pub fuel_flow_kg_s: f64,
    pub mass_kg: f64,
    /// Cumulative since the initial mass (includes LTO fuel added before the record).
    pub fuel_burned_kg: f64,
    pub phase: Phase,
    pub limits: LimitFlags,
    pub status: Status,
    /// The full point-model result when the clean model was evaluated.
    pub point: Option<PointResult>,
}

impl PointOutput {
    fn blank(time_s: f64, status: Status) -> Self {
        let n = f64::NAN;
        PointOutput {
            time_s,
            flight_level: n,
            air_temperature_k: n,
            mach: n,
            true_airspeed_m_s: n,
            rate_of_climb_m_s: n,
            true_airspeed_rate_m_s2: n,
            tailwind_m_s: n,
            tailwind_rate_m_s2: n,
            lift_coefficient: n,
            drag_coefficient: n,
            lift_to_drag: n,
            thrust_n: n,
            overall_efficiency: n,
            fuel_flow_kg_s: n,
            mass_kg: n,
            fuel_burned_kg: n,
            phase: Phase::Unknown,
            limits: LimitFlags::empty(),
            status,
            point: None,
        }
    }
}

/// Derived rates of one point.
#[derive(Debug, Clone, Copy)]
struct Rates {
    rate_of_climb_m_s: f64,
    true_airspeed_m_s: f64,
    true_airspeed_rate_m_s2: f64,
    tailwind_rate_m_s2: f64,
    /// dV/dt over at most ±`ROLL_HALF_WINDOW_S`, for the take-off roll test: a wide
    /// smoothing window would spread the roll's acceleration over the taxi around it.
    roll_acceleration_m_s2: f64,
}

struct Entry<T> {
    tag: Option<T>,
    /// Own time if accepted, else the last accepted time before it (for windowing).
    t_order: f64,
    time_s: f64,
    air: Result<AirPoint, BadPoint>,
    /// The spike test's verdict, kept apart from `air`: the tests of the neighbours
    /// still see this point's raw values, so one verdict cannot cause the next.
    spike: Option<BadPoint>,
    /// Rate of climb, m/s (NaN until the second stage).
    rate_of_climb_m_s: f64,
    /// True airspeed for the dV/dt fit, m/s (NaN until known: from a horizontal speed
    /// it needs the rate of climb).
    true_airspeed_m_s: f64,
    after_gap: bool,
    /// Too few neighbours for the spike test.
    spike_unchecked: bool,
}

impl<T> Entry<T> {
    /// The air state if the point passed every test.
    fn usable(&self) -> Option<&AirPoint> {
        match (&self.air, &self.spike) {
            (Ok(a), None) => Some(a),
            _ => None,
        }
    }

    fn verdict(&self) -> Result<AirPoint, BadPoint> {
        match (&self.air, &self.spike) {
            (Ok(a), None) => Ok(*a),
            (Ok(_), Some(b)) | (Err(b), _) => Err(*b),
        }
    }
}

/// An accepted time and where its point is in the input.
#[derive(Debug, Clone, Copy, Default)]
struct Accepted {
    time_s: f64,
    index: u64,
}

/// Capacity of `RecentTimes`: `TYPICAL_INTERVALS` intervals.
const RECENT_TIMES: usize = TYPICAL_INTERVALS + 1;

/// The latest accepted times, newest last, in a fixed ring: the time order, the typical
/// sampling interval, the trust horizon and the forward-glitch test all read it.
#[derive(Debug, Default)]
struct RecentTimes {
    items: [Accepted; RECENT_TIMES],
    start: usize,
    len: usize,
    /// Older accepted times exist than those kept.
    truncated: bool,
}

impl RecentTimes {
    fn push(&mut self, a: Accepted) {
        if self.len == RECENT_TIMES {
            self.start = (self.start + 1) % RECENT_TIMES;
            self.len -= 1;
            self.truncated = true;
        }
        self.items[(self.start + self.len) % RECENT_TIMES] = a;
        self.len += 1;
    }

    fn pop(&mut self) -> Option<Accepted> {
        let a = self.newest(0)?;
        self.len -= 1;
        Some(a)
    }

    /// The `k`-th newest (0: the newest).
    fn newest(&self, k: usize) -> Option<Accepted> {
        (k < self.len).then(|| self.items[(self.start + self.len - 1 - k) % RECENT_TIMES])
    }

    /// Median of the intervals between the kept times (`None` with fewer than two).
    fn typical_interval_s(&self) -> Option<f64> {
        let mut d = [0.0; TYPICAL_INTERVALS];
        let n = self.len.saturating_sub(1);
        for (k, x) in d.iter_mut().enumerate().take(n) {
            *x = self.newest(k)?.time_s - self.newest(k + 1)?.time_s;
        }
        median(&mut d[..n])
    }
}

/// A point of a run taken as stamped ahead, as it was before.
#[derive(Debug, Clone, Copy)]
struct Unglitched {
    at: Accepted,
    air: Result<AirPoint, BadPoint>,
    after_gap: bool,
}

/// A run of rows taken out as stamped ahead when an earlier row came back; the next row
/// confirms it, or shows that the record follows the run (a gap, then one row stamped
/// back), and then the run is put back and the row that came back is the outlier.
#[derive(Debug, Clone, Copy)]
struct GlitchRun {
    /// Oldest first; `len` of them.
    rows: [Option<Unglitched>; MAX_FORWARD_GLITCH_ROWS],
    len: usize,
    /// The accepted time before the run (−∞: the run started the record).
    before_s: f64,
    /// The row that came back.
    back: Accepted,
}

/// The last usable point dropped from the window (for the secant fallback).
#[derive(Debug, Clone, Copy)]
struct Dropped {
    t_order: f64,
    air: AirPoint,
    true_airspeed_m_s: f64,
}

/// A point with its derived rates, on its way to the integration.
struct Derived<T> {
    tag: T,
    time_s: f64,
    air: Result<AirPoint, BadPoint>,
    rates: Option<Rates>,
    after_gap: bool,
    spike_unchecked: bool,
}

impl<T> Derived<T> {
    /// A ground point accelerating like a take-off roll.
    fn is_roll_candidate(&self) -> bool {
        matches!((&self.air, &self.rates), (Ok(_), Some(r))
            if r.true_airspeed_m_s < GROUND_SPEED_LIMIT_M_S
                && r.roll_acceleration_m_s2 >= ROLL_MIN_ACCELERATION_M_S2)
    }
}

/// How the fuel flow of an integrated point is found.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Clean,
    Lto(LtoMode),
    Ground,
}

#[derive(Debug, Clone, Copy)]
struct Anchor {
    time_s: f64,
    state: FlightState,
    kind: Kind,
    fuel_flow_kg_s: f64,
    phase: Phase,
    flight_level: f64,
    rate_of_climb_m_s: f64,
    /// (η_o, L/D, ṁ) of a computed cruise point, for the cruise means.
    cruise: Option<(f64, f64, f64)>,
}

/// Processes a trajectory point by point. Push samples in order, take results with
/// `next_output`, call `finish` after the last sample, then read `summary`.
pub struct FlightProcessor<'a, T> {
    aircraft: &'a Aircraft,
    options: TrajectoryOptions,
    initial_mass_kg: f64,
    mass_floor_kg: f64,
    half_s: f64,
    /// Smallest half-width of the spike test's window: half the smoothing window, at
    /// least `SPIKE_MIN_HALF_WINDOW_S`, s.
    spike_min_half_s: f64,
    /// Half-width of the spike test's window now: `spike_min_half_s`, or
    /// `SPIKE_WINDOW_INTERVALS` typical sampling intervals (at most
    /// `SPIKE_MAX_HALF_WINDOW_S`) if longer, s. Updated on each push.
    spike_half_s: f64,
    queue: VecDeque<Entry<T>>,
    base: u64,
    next_spike: u64,
    next_vertical: u64,
    next_derive: u64,
    /// The latest accepted times.
    recent: RecentTimes,
    /// A run just taken out as stamped ahead, until the next row confirms it.
    glitch: Option<GlitchRun>,
    dropped_good: Option<Dropped>,
    /// Scratch for the spike test: (Δt, flight level, speed) each side, pair slopes.
    left: Vec<(f64, f64, f64)>,
    right: Vec<(f64, f64, f64)>,
    scratch: Vec<f64>,
    // Integration stage.
    /// Accelerating ground points (and anything after them) waiting to see whether a
    /// lift-off follows.
    held: Vec<Derived<T>>,
    tracker: PhaseTracker,
    anchor: Option<Anchor>,
    pending: Vec<(PointOutput, T)>,
    out: VecDeque<(PointOutput, T)>,
    departure_start_s: Option<f64>,
    last_phase: Option<Phase>,
    totals: Totals,
    summary: Summary,
    finished: bool,
}

impl<'a, T> FlightProcessor<'a, T> {
    /// Checks the options; the error names the field.
    pub fn new(
        aircraft: &'a Aircraft,
        initial_mass_kg: f64,
        options: TrajectoryOptions,
    ) -> Result<Self, ModelError> {
        options.model.validate()?;
        let mtom = aircraft.mtom_kg;
        let mass_floor_kg = MASS_FLOOR_FRACTION * mtom;
        if !(initial_mass_kg.is_finite()
            && initial_mass_kg >= mass_floor_kg
            && initial_mass_kg <= MAX_INITIAL_MASS_FRACTION * mtom)
        {
            return Err(ModelError::InvalidInput {
                field: "initial_mass_kg",
                value: initial_mass_kg,
                allowed: "0.3 to 1.5 times the type's MTOM (Eq. 49)",
            });
        }
        let w = options.smoothing_window_s;
        if !(w.is_finite() && (0.0..=3600.0).contains(&w)) {
            return Err(ModelError::InvalidInput {
                field: "smoothing_window_s",
                value: w,
                allowed: "0 to 3600 s (0: no smoothing, nearest-neighbour differences)",
            });
        }
        let mut summary = Summary {
            aircraft: aircraft.icao().to_string(),
            initial_mass_kg,
            ..Summary::default()
        };
        if initial_mass_kg > mtom * 1.001 {
            summary.warnings.push(format!(
                "initial mass {initial_mass_kg:.0} kg is above the MTOM of {mtom:.0} kg (Eq. 49)"
            ));
        }
        Ok(FlightProcessor {
            aircraft,
            options,
            initial_mass_kg,
            mass_floor_kg,
            half_s: 0.5 * w,
            spike_min_half_s: (0.5 * w).max(SPIKE_MIN_HALF_WINDOW_S),
            spike_half_s: (0.5 * w).max(SPIKE_MIN_HALF_WINDOW_S),
            queue: VecDeque::new(),
            base: 0,
            next_spike: 0,
            next_vertical: 0,
            next_derive: 0,
            recent: RecentTimes::default(),
            glitch: None,
            dropped_good: None,
            left: Vec::new(),
            right: Vec::new(),
            scratch: Vec::new(),
            held: Vec::new(),
            tracker: PhaseTracker::default(),
            anchor: None,
            pending: Vec::new(),
            out: VecDeque::new(),
            departure_start_s: None,
            last_phase: None,
            totals: Totals::default(),
            summary,
            finished: false,
        })
    }

    /// Adds the next sample; `tag` comes back with its result (e.g. the input row).
    pub fn push(&mut self, sample: Sample, tag: T) {
        self.summary.points += 1;
        let t = sample.time_s;
        if t.is_finite() {
            self.settle_glitch(t);
        }
        let time_check = if !t.is_finite() {
            Err(BadPoint::new(
                BadData::InvalidTime,
                "time_s",
                t,
                "seconds or an ISO 8601 time",
            ))
        } else {
            match self.last_time() {
                Some(last) if t == last => Err(BadPoint {
                    reason: BadData::DuplicateTime,
                    detail: Detail {
                        field: "time_s",
                        value: t,
                        context: Context::Repeated,
                    },
                }),
                Some(last) if t < last && !self.reject_forward_run(t) => Err(BadPoint {
                    reason: BadData::TimeNotMonotonic,
                    detail: Detail {
                        field: "time_s",
                        value: t,
                        context: Context::BeforePrevious(last),
                    },
                }),
                _ => Ok(()),
            }
        };
        let mut after_gap = false;
        let t_order = match time_check {
            Ok(()) => {
                after_gap = self.is_gap(t);
                self.recent.push(Accepted {
                    time_s: t,
                    index: self.end(),
                });
                t
            }
            Err(_) => self.last_time().unwrap_or(f64::NEG_INFINITY),
        };
        let air = time_check.and_then(|()| air_point(&sample, self.options.model.constant_gravity));
        let true_airspeed_m_s = match &air {
            Ok(a) if !a.horizontal => a.speed_m_s,
            _ => f64::NAN,
        };
        self.queue.push_back(Entry {
            tag: Some(tag),
            t_order,
            time_s: t,
            air,
            spike: None,
            rate_of_climb_m_s: f64::NAN,
            true_airspeed_m_s,
            after_gap,
            spike_unchecked: false,
        });
        self.advance(false);
    }

    /// The latest accepted time.
    fn last_time(&self) -> Option<f64> {
        self.recent.newest(0).map(|a| a.time_s)
    }

    /// The shortest gap, s, for a typical sampling interval `typical_s`.
    fn gap_threshold_s(&self, typical_s: f64) -> f64 {
        self.options
            .smoothing_window_s
            .max(GAP_INTERVAL_FACTOR * typical_s)
            .max(GAP_MIN_S)
    }

    /// Whether the interval from the last accepted time to `t` is a gap: longer than the
    /// smoothing window, than `GAP_INTERVAL_FACTOR` typical intervals (the median of the
    /// latest ones) and than `GAP_MIN_S`. The second point of a record has no interval
    /// before it to compare with: it is judged by the window and `GAP_MIN_S` alone until
    /// the third arrives, then against the interval to the third.
    fn is_gap(&mut self, t: f64) -> bool {
        let Some(last) = self.recent.newest(0) else {
            return false;
        };
        let dt = t - last.time_s;
        if self.recent.len == 2 && !self.recent.truncated {
            if let Some(first) = self.recent.newest(1) {
                let gap = last.time_s - first.time_s > self.gap_threshold_s(dt);
                // Still waiting in the queue: the newest points are not trusted yet.
                if last.index >= self.next_derive {
                    let idx = (last.index - self.base) as usize;
                    self.queue[idx].after_gap = gap;
                }
            }
        }
        let typical = self.recent.typical_interval_s().unwrap_or(0.0);
        dt > self.gap_threshold_s(typical)
    }

    /// A time `t` earlier than the last accepted one: if the latest accepted points
    /// later than `t` are at most `MAX_FORWARD_GLITCH_ROWS`, and the one before them is
    /// earlier than `t` (or they started the record), they are the outliers (stamped
    /// ahead), not every point after them. They are still in the queue, untested (the
    /// newest points are not trusted before later ones arrive): mark them, and go on
    /// from the point before them. The next row may still show the record follows them
    /// (`settle_glitch`).
    fn reject_forward_run(&mut self, t: f64) -> bool {
        let mut n = 0;
        let before_s = loop {
            match self.recent.newest(n) {
                Some(a) if a.time_s > t => {
                    n += 1;
                    if n > MAX_FORWARD_GLITCH_ROWS {
                        return false;
                    }
                }
                Some(a) if a.time_s < t => break a.time_s,
                // `t` repeats an earlier accepted time.
                Some(_) => return false,
                None if self.recent.truncated => return false,
                None => break f64::NEG_INFINITY,
            }
        };
        let first = match self.recent.newest(n - 1) {
            Some(a) if a.index >= self.next_spike => a.index,
            _ => return false,
        };
        let mut run = GlitchRun {
            rows: [None; MAX_FORWARD_GLITCH_ROWS],
            len: n,
            before_s,
            back: Accepted {
                time_s: t,
                index: self.end(),
            },
        };
        for slot in run.rows[..n].iter_mut().rev() {
            let Some(a) = self.recent.pop() else {
                return false;
            };
            let e = &mut self.queue[(a.index - self.base) as usize];
            *slot = Some(Unglitched {
                at: a,
                air: e.air,
                after_gap: e.after_gap,
            });
            if e.air.is_ok() {
                e.air = Err(BadPoint {
                    reason: BadData::TimeNotMonotonic,
                    detail: Detail {
                        field: "time_s",
                        value: a.time_s,
                        context: Context::AfterNext(t),
                    },
                });
            }
            e.after_gap = false;
        }
        // The run and the bad rows after it are windowed at the time before the run.
        let from = (first - self.base) as usize;
        for e in self.queue.range_mut(from..) {
            e.t_order = before_s;
        }
        self.glitch = Some(run);
        true
    }

    /// The row after one that took out a run stamped ahead (`t`, a valid time): if it
    /// is later than the run, the record follows the run after all (it was a gap and
    /// the row that came back was stamped back): put the run back, and make that row
    /// the outlier. Otherwise the run stays out.
    fn settle_glitch(&mut self, t: f64) {
        let Some(run) = self.glitch.take() else {
            return;
        };
        let rows = &run.rows[..run.len];
        let (Some(Some(first)), Some(Some(last))) = (rows.first(), rows.last()) else {
            return;
        };
        let untouched = first.at.index >= self.next_spike
            && self.recent.newest(0).map(|a| a.index) == Some(run.back.index);
        if t <= last.at.time_s || !untouched {
            return;
        }
        self.recent.pop();
        let back = &mut self.queue[(run.back.index - self.base) as usize];
        if back.air.is_ok() {
            back.air = Err(BadPoint {
                reason: BadData::TimeNotMonotonic,
                detail: Detail {
                    field: "time_s",
                    value: run.back.time_s,
                    context: Context::BeforePrevious(last.at.time_s),
                },
            });
        }
        back.after_gap = false;
        let (base, from) = (self.base, first.at.index);
        for u in rows.iter().flatten() {
            let e = &mut self.queue[(u.at.index - base) as usize];
            e.air = u.air;
            e.after_gap = u.after_gap;
            self.recent.push(u.at);
        }
        // Each row is windowed at the latest accepted time at or before it again.
        let mut cur = run.before_s;
        let mut next = rows.iter().flatten().peekable();
        for (k, e) in self.queue.range_mut((from - base) as usize..).enumerate() {
            if let Some(u) = next.next_if(|u| u.at.index == from + k as u64) {
                cur = u.at.time_s;
            }
            e.t_order = cur;
        }
    }

    /// The next result in input order, when it is ready.
    pub fn next_output(&mut self) -> Option<(PointOutput, T)> {
        self.out.pop_front()
    }

    /// Processes everything still waiting and closes the summary.
    pub fn finish(&mut self) {
        if self.finished {
            return;
        }
        self.advance(true);
        self.release_held(false);
        self.close();
        self.finished = true;
    }

    /// Points held inside (windows, a take-off roll, a bridged run, ready results):
    /// bounded by the window and `MAX_PENDING_POINTS`, not by the record's length.
    pub fn buffered_points(&self) -> usize {
        self.queue.len() + self.held.len() + self.pending.len() + self.out.len()
    }

    /// The summary (complete after `finish`).
    pub fn summary(&self) -> &Summary {
        &self.summary
    }

    fn end(&self) -> u64 {
        self.base + self.queue.len() as u64
    }

    fn entry(&self, index: u64) -> &Entry<T> {
        &self.queue[(index - self.base) as usize]
    }

    /// Whether every point up to half a window after `t` has passed the stage that
    /// `next` is the first index not yet through: the first one waiting is beyond, or
    /// all have passed and no later point can come within (`horizon`: the trusted time).
    fn done_beyond(&self, next: u64, t: f64, horizon: f64) -> bool {
        if next < self.end() {
            self.entry(next).t_order > t + self.half_s
        } else {
            horizon > t + self.half_s
        }
    }

    fn advance(&mut self, finishing: bool) {
        // The spike window follows the sampling; the points waiting for their test and
        // the points kept for later tests follow it. It changes slowly (a median of the
        // latest intervals); points dropped before it widens (after a change to a
        // slower rate) stay dropped, so the first tests at the new rate may see fewer
        // neighbours before them.
        let typical = self.recent.typical_interval_s().unwrap_or(0.0);
        self.spike_half_s = self
            .spike_min_half_s
            .max((SPIKE_WINDOW_INTERVALS * typical).min(SPIKE_MAX_HALF_WINDOW_S));
        // The newest accepted points may be stamped ahead: trust the time before them,
        // and leave them and everything after them untouched.
        let (horizon, untrusted_from) = if finishing {
            (f64::INFINITY, u64::MAX)
        } else {
            let k = MAX_FORWARD_GLITCH_ROWS;
            (
                self.recent
                    .newest(k)
                    .map_or(f64::NEG_INFINITY, |a| a.time_s),
                self.recent
                    .newest(k - 1)
                    .or_else(|| self.recent.newest(self.recent.len.saturating_sub(1)))
                    .map_or(u64::MAX, |a| a.index),
            )
        };
        // Spike test: the raw neighbours up to half its window ahead.
        while self.next_spike < self.end() {
            let i = self.next_spike;
            let e = self.entry(i);
            if i >= untrusted_from || (e.air.is_ok() && e.t_order + self.spike_half_s >= horizon) {
                break;
            }
            self.spike_test(i);
            self.next_spike += 1;
        }
        // Rate of climb: every point within half a window ahead has been spike-tested
        // (and, if the window is too short for a fit, the next usable point, for the
        // secant).
        while self.next_vertical < self.next_spike {
            let i = self.next_vertical;
            let e = self.entry(i);
            if e.usable().is_some()
                && !finishing
                && (!self.done_beyond(self.next_spike, e.t_order, horizon)
                    || !self.secant_ready(i, self.next_spike, |_| true))
            {
                break;
            }
            if let Some(a) = e.usable().copied() {
                let (roc, tas) = self.vertical(i, a);
                let idx = (i - self.base) as usize;
                self.queue[idx].rate_of_climb_m_s = roc;
                self.queue[idx].true_airspeed_m_s = tas;
            }
            self.next_vertical += 1;
        }
        // dV/dt and wind rate: every point within half a window ahead has its true
        // airspeed (from a horizontal speed, after the rate of climb: one more stage).
        while self.next_derive < self.next_vertical {
            let i = self.next_derive;
            let e = self.entry(i);
            let ahead = match e.usable() {
                Some(a) if a.horizontal => self.next_vertical,
                _ => self.next_spike,
            };
            let has_tas = |e: &Entry<T>| e.true_airspeed_m_s.is_finite();
            if e.usable().is_some()
                && !finishing
                && (!self.done_beyond(ahead, e.t_order, horizon)
                    || !self.secant_ready(i, self.next_vertical, has_tas))
            {
                break;
            }
            let rates = e.usable().map(|a| self.rates(i, *a));
            let idx = (i - self.base) as usize;
            self.next_derive += 1;
            // Each entry is passed on exactly once (the index only moves forward).
            let Some(tag) = self.queue[idx].tag.take() else {
                continue;
            };
            let e = &self.queue[idx];
            let d = Derived {
                tag,
                time_s: e.time_s,
                air: e.verdict(),
                rates,
                after_gap: e.after_gap,
                spike_unchecked: e.spike_unchecked && e.usable().is_some(),
            };
            self.route(d);
        }
        // Drop what no later window can reach (the spike test's is the widest).
        let t_ref = if self.next_derive < self.end() {
            self.entry(self.next_derive).t_order
        } else {
            self.last_time().unwrap_or(f64::NEG_INFINITY)
        };
        while self.base < self.next_derive {
            let front = &self.queue[0];
            if front.t_order >= t_ref - self.spike_half_s && front.air.is_ok() {
                break;
            }
            let Some(e) = self.queue.pop_front() else {
                break;
            };
            if let Some(a) = e.usable() {
                self.dropped_good = Some(Dropped {
                    t_order: e.t_order,
                    air: *a,
                    true_airspeed_m_s: e.true_airspeed_m_s,
                });
            }
            self.base += 1;
        }
    }

    /// Compares the point with the robust local line through its neighbours' raw
    /// values (Theil–Sen: median of the slopes of the pairs across the point, median
    /// intercept). A line, unlike the median of the neighbours, follows a steady climb or
    /// acceleration however the window is placed; the medians make it ignore a spike
    /// among the neighbours. With fewer than `SPIKE_MIN_PER_SIDE` neighbours on one side
    /// (the ends of a record, next to a gap) the line is the Theil–Sen line through all
    /// of them (at least `SPIKE_MIN_ONE_SIDE` on the other side), extrapolated to the
    /// point; with fewer, the point is `spike_unchecked`. The window is
    /// `spike_half_s` each side. The point must be farther from the line than
    /// `spike_allowance`; with neighbours on both sides, also farther from the lines
    /// through each side's (a corner, a step).
    fn spike_test(&mut self, i: u64) {
        let idx = (i - self.base) as usize;
        let (t, a) = match &self.queue[idx].air {
            Ok(a) => (self.queue[idx].t_order, *a),
            Err(_) => return,
        };
        let half = self.spike_half_s;
        let (mut left, mut right) = (
            std::mem::take(&mut self.left),
            std::mem::take(&mut self.right),
        );
        left.clear();
        right.clear();
        let near = |e: &Entry<T>| match &e.air {
            Ok(b) if (e.t_order - t).abs() <= half && e.t_order != t => {
                Some((e.t_order - t, b.flight_level, b.speed_m_s))
            }
            _ => None,
        };
        for e in self.queue.range(..idx).rev() {
            if left.len() == SPIKE_MAX_PER_SIDE || e.t_order < t - half {
                break;
            }
            left.extend(near(e));
        }
        for e in self.queue.range(idx + 1..) {
            if right.len() == SPIKE_MAX_PER_SIDE || e.t_order > t + half {
                break;
            }
            right.extend(near(e));
        }
        let mut verdict = None;
        let two_sided = left.len() >= SPIKE_MIN_PER_SIDE && right.len() >= SPIKE_MIN_PER_SIDE;
        let one_sided = !two_sided && left.len().max(right.len()) >= SPIKE_MIN_ONE_SIDE;
        if two_sided || one_sided {
            let speed_field = if a.horizontal {
                "horizontal_airspeed_m_s"
            } else {
                "true_airspeed_m_s"
            };
            type Get = fn(&(f64, f64, f64)) -> f64;
            let tests: [(Get, f64, f64, BadData, &'static str); 2] = [
                (
                    |p| p.1,
                    a.flight_level,
                    SPIKE_FLIGHT_LEVEL,
                    BadData::SpikeAltitude,
                    "flight_level",
                ),
                (
                    |p| p.2,
                    a.speed_m_s,
                    SPIKE_SPEED_M_S,
                    BadData::SpikeSpeed,
                    speed_field,
                ),
            ];
            for (get, x, threshold, reason, field) in tests {
                let all = || left.iter().chain(right.iter()).map(|p| (p.0, get(p)));
                let line = if two_sided {
                    robust_line_at_centre(
                        left.iter().map(|p| (p.0, get(p))),
                        right.iter().map(|p| (p.0, get(p))),
                        &mut self.scratch,
                    )
                } else {
                    robust_line_through(all(), &mut self.scratch)
                };
                let Some(line) = line else { continue };
                let fit = line.at_centre;
                let off = (x - fit).abs();
                // The allowance is at least the threshold: most points need no more.
                if off <= threshold {
                    continue;
                }
                let allowed = spike_allowance(threshold, &line, all(), &mut self.scratch);
                if off <= allowed {
                    continue;
                }
                // Off the line across the point, but where the line through the
                // neighbours on one side leads: a corner the line across cuts (a
                // level-off, the start of the take-off roll between coarse samples),
                // or a step, not a spike.
                let leads_to_x = |side: &[(f64, f64, f64)], scratch: &mut Vec<f64>| {
                    let pts = || side.iter().map(|p| (p.0, get(p)));
                    robust_line_through(pts(), scratch).is_some_and(|l| {
                        let off = (x - l.at_centre).abs();
                        off <= threshold || off <= spike_allowance(threshold, &l, pts(), scratch)
                    })
                };
                if two_sided
                    && (leads_to_x(&left, &mut self.scratch)
                        || leads_to_x(&right, &mut self.scratch))
                {
                    continue;
                }
                verdict = Some(BadPoint {
                    reason,
                    detail: Detail {
                        field,
                        value: x,
                        context: Context::Spike { fit, allowed },
                    },
                });
                break;
            }
        }
        self.left = left;
        self.right = right;
        self.queue[idx].spike = verdict;
        self.queue[idx].spike_unchecked = !(two_sided || one_sided);
    }

    /// Whether entry `i`'s derivative can be taken now as far as the secant fallback
    /// goes: its window (±`half_s`) holds another usable point with a value for `ok` (a
    /// fit, no secant), or the first usable point after it with one is before `limit`
    /// (through the stage it needs, its spike verdict final), or more than
    /// `MAX_PENDING_POINTS` points wait after it (bounded memory: the secant is then
    /// one-sided).
    fn secant_ready(&self, i: u64, limit: u64, ok: impl Fn(&Entry<T>) -> bool) -> bool {
        let idx = (i - self.base) as usize;
        let t = self.queue[idx].t_order;
        let half = self.half_s;
        let usable = |e: &&Entry<T>| e.usable().is_some() && ok(e);
        let in_window = |e: &&Entry<T>| (e.t_order - t).abs() <= half && e.t_order != t;
        let before = self.queue.range(..idx).rev();
        let fit = before
            .take_while(|e| e.t_order >= t - half)
            .filter(usable)
            .any(|e| in_window(&e));
        let lim = ((limit.max(i + 1) - self.base) as usize).min(self.queue.len());
        fit || self.queue.range(idx + 1..lim).any(|e| usable(&e))
            || limit.saturating_sub(i) > MAX_PENDING_POINTS as u64
    }

    /// The nearest usable neighbours of entry `i` with a value for `ok`, before it and
    /// after it (before `limit`: through the stage it needs), for the secant fallback.
    fn neighbours(
        &self,
        i: u64,
        limit: u64,
        ok: impl Fn(&Entry<T>) -> bool,
    ) -> (Option<Neighbour>, Option<Neighbour>) {
        let idx = (i - self.base) as usize;
        let pick = |e: &Entry<T>| {
            e.usable()
                .filter(|_| ok(e))
                .map(|a| (e.t_order, *a, e.true_airspeed_m_s))
        };
        let prev = self.queue.range(..idx).rev().find_map(pick).or_else(|| {
            self.dropped_good
                .map(|d| (d.t_order, d.air, d.true_airspeed_m_s))
        });
        let lim = ((limit.max(i + 1) - self.base) as usize).min(self.queue.len());
        let next = self.queue.range(idx + 1..lim).find_map(pick);
        (prev, next)
    }

    /// Rate of climb at entry `i` (given, or from the smoothed flight-level slope by
    /// Eq. 15) and its true airspeed (√(V_h² + (dh/dt)²) from a horizontal speed).
    fn vertical(&self, i: u64, a: AirPoint) -> (f64, f64) {
        let t = self.entry(i).t_order;
        let mut fl = LineFit::default();
        for e in self.queue.iter() {
            let Some(b) = e.usable() else { continue };
            let w = window_weight(e.t_order - t, self.half_s);
            if w > 0.0 {
                fl.add(e.t_order - t, b.flight_level, w);
            }
        }
        let fl_rate = fl.slope().unwrap_or_else(|| {
            let (prev, next) = self.neighbours(i, self.next_spike, |_| true);
            secant(t, a.flight_level, prev, next, |(_, b, _)| b.flight_level)
        });
        let isa = isa_temperature_k(a.flight_level);
        let roc = match a.vertical {
            Vertical::RateOfClimb(r) => r,
            Vertical::PressureAltitudeRate(ft_min) => rate_of_climb_from_flight_level_rate(
                ft_min / 6000.0,
                a.air_temperature_k,
                isa,
                a.gravity_m_s2,
            ),
            Vertical::Derive => rate_of_climb_from_flight_level_rate(
                fl_rate,
                a.air_temperature_k,
                isa,
                a.gravity_m_s2,
            ),
        };
        let tas = if a.horizontal {
            a.speed_m_s.hypot(roc)
        } else {
            a.speed_m_s
        };
        (roc, tas)
    }

    /// Smoothed slopes of true airspeed and tail wind at entry `i`.
    fn rates(&self, i: u64, a: AirPoint) -> Rates {
        let e = self.entry(i);
        let t = e.t_order;
        let (mut v, mut v_roll) = (LineFit::default(), LineFit::default());
        let (mut we, mut wn) = (LineFit::default(), LineFit::default());
        let roll_half = self.half_s.min(ROLL_HALF_WINDOW_S);
        for e in self.queue.iter() {
            let Some(b) = e.usable() else { continue };
            let dt = e.t_order - t;
            let w = window_weight(dt, self.half_s);
            if w > 0.0 && e.true_airspeed_m_s.is_finite() {
                v.add(dt, e.true_airspeed_m_s, w);
                we.add(dt, b.wind_east_m_s, w);
                wn.add(dt, b.wind_north_m_s, w);
                v_roll.add(dt, e.true_airspeed_m_s, window_weight(dt, roll_half));
            }
        }
        let (prev, next) =
            self.neighbours(i, self.next_vertical, |e| e.true_airspeed_m_s.is_finite());
        let tas = e.true_airspeed_m_s;
        let v_secant = || secant(t, tas, prev, next, |(_, _, v)| v);
        let v_rate = v.slope().unwrap_or_else(v_secant);
        let roll_acceleration_m_s2 = v_roll.slope().unwrap_or_else(v_secant);
        // Eq. (13)'s dV_w/dt is the inertial force of a changing wind: the rate of change
        // of the wind *vector* along the heading. Differentiating V_tw of Eq. (12) itself
        // would add a spurious V_w·dβ_h/dt in every turn (1.4 m/s², a third of the cruise
        // thrust, in a rate-one turn with 43 m/s of wind), though a uniform wind exerts
        // no force on a turning aircraft.
        let tw_rate = match a.heading_deg {
            Some(h) => {
                let de = we.slope().unwrap_or_else(|| {
                    secant(t, a.wind_east_m_s, prev, next, |(_, b, _)| b.wind_east_m_s)
                });
                let dn = wn.slope().unwrap_or_else(|| {
                    secant(t, a.wind_north_m_s, prev, next, |(_, b, _)| {
                        b.wind_north_m_s
                    })
                });
                de * h.to_radians().sin() + dn * h.to_radians().cos()
            }
            None => 0.0,
        };
        Rates {
            rate_of_climb_m_s: e.rate_of_climb_m_s,
            true_airspeed_m_s: tas,
            true_airspeed_rate_m_s2: v_rate,
            tailwind_rate_m_s2: tw_rate,
            roll_acceleration_m_s2,
        }
    }

    /// Holds a possible take-off roll until the lift-off (or its absence) shows what it
    /// was; everything else goes straight to the integration.
    fn route(&mut self, d: Derived<T>) {
        let candidate = d.is_roll_candidate();
        if self.held.is_empty() && !candidate {
            return self.commit(d, false);
        }
        match (&d.air, &d.rates) {
            (Ok(_), Some(r)) if !candidate => {
                let lift_off = r.true_airspeed_m_s >= GROUND_SPEED_LIMIT_M_S;
                self.release_held(lift_off);
                self.commit(d, false);
            }
            _ => {
                // A candidate, or a bad point within the roll.
                let t0 = self.held.first().map_or(d.time_s, |h| h.time_s);
                let too_long = d.time_s - t0 > ROLL_MAX_S || self.held.len() >= MAX_PENDING_POINTS;
                self.held.push(d);
                if too_long {
                    self.release_held(false);
                }
            }
        }
    }

    /// Integrates the held points: the accelerating ones as the take-off roll if
    /// `roll`, as ground points otherwise.
    fn release_held(&mut self, roll: bool) {
        for d in std::mem::take(&mut self.held) {
            let is_roll = roll && d.is_roll_candidate();
            self.commit(d, is_roll);
        }
    }

    fn bridged(
        &mut self,
        tag: T,
        time_s: f64,
        bad: BadPoint,
        after_gap: bool,
        air: Option<(AirPoint, Rates)>,
    ) {
        let mut status = Status::new(StatusKind::Bridged(bad.reason));
        status.detail = Some(bad.detail);
        status.after_gap = after_gap;
        let mut o = PointOutput::blank(time_s, status);
        if let Some((a, r)) = air {
            fill_air(&mut o, &a, &r);
        }
        *self.totals.bridged.entry(bad.reason.name()).or_insert(0) += 1;
        self.summary.points_bridged += 1;
        self.park(o, tag);
    }

    /// Keeps a bridged or filtered point for the next good one (which gives its mass).
    fn park(&mut self, o: PointOutput, tag: T) {
        self.pending.push((o, tag));
        if self.pending.len() >= MAX_PENDING_POINTS {
            self.flush_pending(None);
        }
    }

    fn lto_fuel_flow(&self, mode: &LtoMode) -> f64 {
        mode_fuel_flow_kg_s(self.aircraft, mode)
    }

    /// Fuel and time of the departure part of the LTO cycle before a record that starts
    /// airborne: all of take-off, and the share of climb-out below the first point.
    fn missing_departure(&self, flight_level: f64) -> (f64, f64) {
        let share = (flight_level / CLEAN_CONFIGURATION_MIN_FL).clamp(0.0, 1.0);
        let t_climb = CLIMB_OUT.time_s * share;
        let fuel = self.lto_fuel_flow(&TAKE_OFF) * TAKE_OFF.time_s
            + self.lto_fuel_flow(&CLIMB_OUT) * t_climb;
        (fuel, TAKE_OFF.time_s + t_climb)
    }

    /// Phase, fuel flow and mass of one point; it becomes the new anchor unless bad
    /// or filtered. `roll`: a ground point that is part of the take-off roll.
    fn commit(&mut self, d: Derived<T>, roll: bool) {
        let Derived {
            tag,
            time_s,
            air,
            rates,
            after_gap,
            spike_unchecked,
        } = d;
        let (a, r) = match (air, rates) {
            (Ok(a), Some(r)) => (a, r),
            (Err(bad), _) => return self.bridged(tag, time_s, bad, after_gap, None),
            // Rates are computed for every good point; keep the row if that ever fails.
            (Ok(_), None) => {
                let bad = BadPoint::new(BadData::ModelRejected, "rates", f64::NAN, "derived");
                return self.bridged(tag, time_s, bad, after_gap, None);
            }
        };
        let mut tracker = self.tracker;
        let mut phase = tracker.classify(a.flight_level, r.true_airspeed_m_s, r.rate_of_climb_m_s);
        if roll {
            phase = Phase::TakeOff;
        }
        let starts_departure =
            phase != Phase::Ground && matches!(self.last_phase, None | Some(Phase::Ground));
        let mut departure_start = self.departure_start_s;
        let mut added = (0.0, 0.0);
        if starts_departure {
            departure_start = Some(time_s);
            // The record starts airborne in a climb: its take-off is missing.
            if self.anchor.is_none()
                && self.options.lto
                && !roll
                && is_climbing(r.rate_of_climb_m_s)
            {
                added = self.missing_departure(a.flight_level);
                departure_start = Some(time_s - added.1);
            }
        }
        let departure_mode = || {
            if time_s - departure_start.unwrap_or(time_s) < TAKE_OFF.time_s {
                TAKE_OFF
            } else {
                CLIMB_OUT
            }
        };
        let kind = if roll {
            // Take-off thrust from brake release; the clean model cannot describe the
            // roll, and no fuel would lose ~50 kg for an A320.
            Kind::Lto(if self.options.lto {
                departure_mode()
            } else {
                TAKE_OFF
            })
        } else if phase == Phase::Ground {
            Kind::Ground
        } else if self.options.lto && phase.is_lto() {
            Kind::Lto(if phase == Phase::Approach {
                APPROACH
            } else {
                departure_mode()
            })
        } else {
            Kind::Clean
        };
        let state = FlightState {
            mass_kg: self.initial_mass_kg,
            mach: r.true_airspeed_m_s / speed_of_sound_m_s(a.air_temperature_k),
            flight_level: a.flight_level,
            temperature: a.temperature,
            rate_of_climb_m_s: r.rate_of_climb_m_s,
            true_airspeed_rate_m_s2: r.true_airspeed_rate_m_s2,
            tailwind_m_s: a.tailwind_m_s,
            tailwind_rate_m_s2: r.tailwind_rate_m_s2,
            latitude_deg: a.latitude_deg,
            ground_track: a.ground_track,
        };
        let opts = self.options.model;
        let eval = |m: f64| {
            evaluate(
                self.aircraft,
                &FlightState {
                    mass_kg: m,
                    ..state
                },
                &opts,
            )
        };
        let rate_of = |kind: Kind| match kind {
            Kind::Ground if self.options.taxi_fuel => {
                self.aircraft.record.flight_idle_fuel_flow_kg_s
            }
            Kind::Ground => 0.0,
            Kind::Lto(mode) => self.lto_fuel_flow(&mode),
            Kind::Clean => f64::NAN,
        };
        let floor = self.mass_floor_kg;

        // Mass here: from the anchor over the interval, or the initial mass.
        let start_mass = self.initial_mass_kg - added.0;
        let (mass, result): (f64, Option<PointResult>) = match (&self.anchor, kind) {
            (None, Kind::Clean) => match eval(start_mass.max(floor)) {
                Ok(p) => (start_mass, Some(p)),
                Err(e) => return self.rejected(tag, time_s, e, after_gap, a, r),
            },
            (None, _) => (start_mass, None),
            (Some(an), Kind::Clean) => {
                let dt = time_s - an.time_s;
                let m0 = an.state.mass_kg;
                let guess = match eval((m0 - an.fuel_flow_kg_s * dt).max(floor)) {
                    Ok(p) => p,
                    Err(e) => return self.rejected(tag, time_s, e, after_gap, a, r),
                };
                let steps = (dt / MAX_INTEGRATION_STEP_S).ceil().max(1.0) as u32;
                let rk4 = if an.kind == Kind::Clean {
                    integrate_mass(self.aircraft, &an.state, &state, dt, m0, &opts, steps).ok()
                } else {
                    None
                };
                match rk4 {
                    Some(step) => (step.final_mass_kg, Some(step.end_point)),
                    // Mixed interval (or RK4 refused an interior state): trapezoid.
                    None => (
                        m0 - 0.5 * dt * (an.fuel_flow_kg_s + guess.fuel_flow_kg_s),
                        None,
                    ),
                }
            }
            (Some(an), k) => {
                let dt = time_s - an.time_s;
                let m = an.state.mass_kg - 0.5 * dt * (an.fuel_flow_kg_s + rate_of(k));
                (m, None)
            }
        };
        // Below the floor: hold the mass there and count no more fuel.
        let at_floor = mass < floor;
        let mass = mass.max(floor);
        // The point model at the mass of the point (RK4 gives it, unless clamped).
        let result = match (kind, result) {
            (Kind::Clean, Some(p)) if !at_floor => Some(p),
            (Kind::Clean, _) => match eval(mass) {
                Ok(p) => Some(p),
                Err(e) => return self.rejected(tag, time_s, e, after_gap, a, r),
            },
            _ => None,
        };

        // Output of this point.
        let state = FlightState {
            mass_kg: mass,
            ..state
        };
        let mut o = PointOutput::blank(time_s, Status::new(StatusKind::Ok));
        fill_air(&mut o, &a, &r);
        o.mach = state.mach;
        o.phase = phase;
        o.status.after_gap = after_gap;
        o.status.spike_unchecked = spike_unchecked;
        let fuel_flow = match (kind, &result) {
            (Kind::Clean, Some(p)) => {
                o.lift_coefficient = p.lift_coefficient;
                o.drag_coefficient = p.drag_coefficient;
                o.lift_to_drag = p.lift_to_drag;
                o.thrust_n = p.thrust_n;
                o.overall_efficiency = p.overall_efficiency_in_service;
                o.status.model_flags = p.flags;
                o.point = Some(*p);
                o.limits = check_state(self.aircraft, &state, p, true);
                p.fuel_flow_kg_s
            }
            (Kind::Lto(mode), _) => {
                o.status.kind = StatusKind::Lto(lto_token(&mode));
                o.thrust_n = mode_thrust_n(self.aircraft, &mode);
                // C_L does not depend on the configuration; C_D and L/D of the clean polar
                // would be wrong with flaps out, so they are left empty.
                if let Ok(p) = eval(mass) {
                    o.lift_coefficient = p.lift_coefficient;
                }
                rate_of(kind)
            }
            _ => {
                o.status.kind = StatusKind::Ground;
                rate_of(kind)
            }
        };
        o.fuel_flow_kg_s = fuel_flow;
        if spike_unchecked {
            self.summary.points_spike_unchecked += 1;
        }
        if !o.limits.is_empty() {
            self.summary.points_outside_envelope += 1;
        }
        if self.options.filter_envelope && !o.limits.is_empty() {
            o.status.kind = StatusKind::Filtered;
            self.summary.points_filtered += 1;
            self.park(o, tag);
            return;
        }

        // Commit: this point becomes the anchor; bridged points between get their mass.
        self.tracker = tracker;
        self.departure_start_s = departure_start;
        self.last_phase = Some(phase);
        if added.1 > 0.0 {
            self.totals.add(Phase::TakeOff, added.0, added.1);
            self.summary.lto_added_fuel_kg += added.0;
            self.summary.lto_added_time_s += added.1;
        }
        match kind {
            Kind::Clean => self.summary.points_computed += 1,
            Kind::Lto(_) => self.summary.points_lto += 1,
            Kind::Ground => self.summary.points_ground += 1,
        }
        if at_floor {
            o.status.mass_floor = true;
            self.summary.points_at_mass_floor += 1;
            if self.summary.points_at_mass_floor == 1 {
                self.summary.warnings.push(format!(
                    "at t = {time_s} s the mass would drop below {floor:.0} kg ({MASS_FLOOR_FRACTION} MTOM): \
                     it is held there and later fuel is not counted (initial mass too low, or a wrong record)"
                ));
            }
        }
        self.totals.phases[phase.index()].points += 1;
        let cruise = match (&result, kind, phase) {
            (Some(p), Kind::Clean, Phase::Cruise) => Some((
                p.overall_efficiency_in_service,
                p.lift_to_drag,
                p.fuel_flow_kg_s,
            )),
            _ => None,
        };
        let (t0, m0) = match &self.anchor {
            Some(an) => {
                let dt = time_s - an.time_s;
                let fuel = an.state.mass_kg - mass;
                self.totals.add(an.phase, 0.5 * fuel, 0.5 * dt);
                self.totals.add(phase, 0.5 * fuel, 0.5 * dt);
                if let Some((e, l, f)) = an.cruise {
                    self.totals.add_cruise(0.5 * dt, e, l, f);
                }
                if let Some((e, l, f)) = cruise {
                    self.totals.add_cruise(0.5 * dt, e, l, f);
                }
                self.summary.longest_interval_s = self.summary.longest_interval_s.max(dt);
                if dt > LONG_INTERVAL_S {
                    o.status.long_interval = true;
                    self.summary.long_intervals += 1;
                }
                (an.time_s, an.state.mass_kg)
            }
            None => {
                self.totals.first_time_s = Some(time_s);
                (time_s, mass)
            }
        };
        self.totals.last_time_s = Some(time_s);
        self.flush_pending(Some((t0, m0, time_s, mass)));
        o.mass_kg = mass;
        o.fuel_burned_kg = self.initial_mass_kg - mass;
        self.out.push_back((o, tag));
        self.anchor = Some(Anchor {
            time_s,
            state,
            kind,
            fuel_flow_kg_s: fuel_flow,
            phase,
            flight_level: a.flight_level,
            rate_of_climb_m_s: r.rate_of_climb_m_s,
            cruise,
        });
    }

    fn rejected(
        &mut self,
        tag: T,
        time_s: f64,
        e: ModelError,
        after_gap: bool,
        a: AirPoint,
        r: Rates,
    ) {
        let detail = match e {
            ModelError::InvalidInput {
                field,
                value,
                allowed,
            } => Detail::allowed(field, value, allowed),
            ModelError::NoSolution { what } => Detail::allowed(what, f64::NAN, "a solution"),
            _ => Detail::allowed("model", f64::NAN, "a valid state"),
        };
        let bad = BadPoint {
            reason: BadData::ModelRejected,
            detail,
        };
        self.bridged(tag, time_s, bad, after_gap, Some((a, r)));
    }

    /// Gives the waiting points their mass: linear in time between the two good points
    /// around them; a point whose time is unusable (missing, repeated, out of order)
    /// takes the mass of the row before it, so the mass column never rises.
    fn flush_pending(&mut self, span: Option<(f64, f64, f64, f64)>) {
        let mut last = self
            .anchor
            .map_or(self.initial_mass_kg, |an| an.state.mass_kg);
        for (mut o, tag) in self.pending.drain(..) {
            let time_usable = !matches!(
                o.status.kind,
                StatusKind::Bridged(
                    BadData::InvalidTime | BadData::DuplicateTime | BadData::TimeNotMonotonic
                )
            );
            let m = match span {
                Some((t0, m0, t1, m1))
                    if time_usable && t1 > t0 && o.time_s >= t0 && o.time_s <= t1 =>
                {
                    (m0 + (m1 - m0) * (o.time_s - t0) / (t1 - t0)).min(last)
                }
                _ => last,
            };
            last = m;
            o.mass_kg = m;
            o.fuel_burned_kg = self.initial_mass_kg - m;
            self.out.push_back((o, tag));
        }
    }

    fn close(&mut self) {
        self.flush_pending(None);
        let mut final_mass = self
            .anchor
            .map_or(self.initial_mass_kg, |a| a.state.mass_kg);
        if self.options.lto {
            if let Some(an) = self.anchor {
                if an.phase != Phase::Ground && is_descending(an.rate_of_climb_m_s) {
                    // The record ends airborne on the way down: the rest of the approach
                    // (Section 8).
                    let share = (an.flight_level / CLEAN_CONFIGURATION_MIN_FL).clamp(0.0, 1.0);
                    let t = APPROACH.time_s * share;
                    let fuel = (self.lto_fuel_flow(&APPROACH) * t)
                        .min(final_mass - self.mass_floor_kg)
                        .max(0.0);
                    self.totals.add(Phase::Approach, fuel, t);
                    self.summary.lto_added_fuel_kg += fuel;
                    self.summary.lto_added_time_s += t;
                    final_mass -= fuel;
                }
            }
        }
        let s = &mut self.summary;
        s.final_mass_kg = final_mass;
        s.trip_fuel_kg = self.initial_mass_kg - final_mass;
        s.duration_s = match (self.totals.first_time_s, self.totals.last_time_s) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        s.phases = self.totals.phase_map();
        let (e, l, f) = self.totals.cruise_means();
        s.cruise_mean_overall_efficiency = e;
        s.cruise_mean_lift_to_drag = l;
        s.cruise_mean_fuel_flow_kg_s = f;
        s.bridged_by_reason = self
            .totals
            .bridged
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect();
        if s.points > 0 && s.points_bridged * 2 > s.points {
            s.warnings.push(format!(
                "{} of {} points were bridged: check the column units (see the status column)",
                s.points_bridged, s.points
            ));
        }
        if s.points_spike_unchecked > 0 {
            let n = s.points_spike_unchecked;
            s.warnings.push(format!(
                "{n} point{} could not be checked for spikes (too few neighbours in \
                 the spike window, ±{:.0} s or {SPIKE_WINDOW_INTERVALS} sampling intervals up to \
                 ±{SPIKE_MAX_HALF_WINDOW_S:.0} s; status spike_unchecked): used as recorded",
                if n == 1 { "" } else { "s" },
                self.spike_min_half_s
            ));
        }
        if s.long_intervals > 0 {
            s.warnings.push(format!(
                "{} integration intervals are longer than {LONG_INTERVAL_S:.0} s (longest {:.0} s): \
                 the state is interpolated linearly across them (status long_interval)",
                s.long_intervals, s.longest_interval_s
            ));
        }
        if s.points_computed + s.points_lto == 0 && s.points > 0 {
            s.warnings
                .push("no airborne point could be computed".into());
        }
    }
}

/// A neighbour for the secant: (time, air state, true airspeed).
type Neighbour = (f64, AirPoint, f64);

/// Slope through the nearest neighbours when the window holds fewer than two points.
fn secant(
    t: f64,
    x: f64,
    prev: Option<Neighbour>,
    next: Option<Neighbour>,
    f: impl Fn(Neighbour) -> f64,
) -> f64 {
    match (prev, next) {
        (Some(p), Some(n)) => (f(n) - f(p)) / (n.0 - p.0),
        (Some(p), None) => (x - f(p)) / (t - p.0),
        (None, Some(n)) => (f(n) - x) / (n.0 - t),
        (None, None) => 0.0,
    }
}

/// How far from the robust `line` through `points` a value at the centre may be before
/// it is a spike: `threshold`, or `SPIKE_SCATTER_FACTOR` times the points' median
/// distance from the line if that is more. On a line (cruise, a steady climb) the
/// points lie on it and the threshold applies; where the record bends between the
/// samples (a level-off or a change of climb rate sampled every 30 or 60 s) a line
/// cannot follow it, the neighbours themselves lie off it, and the test asks for
/// proportionally more.
fn spike_allowance(
    threshold: f64,
    line: &RobustLine,
    points: impl Iterator<Item = (f64, f64)>,
    scratch: &mut Vec<f64>,
) -> f64 {
    let scatter = line.scatter(points, scratch);
    if scatter.is_finite() {
        threshold.max(SPIKE_SCATTER_FACTOR * scatter)
    } else {
        threshold
    }
}

fn fill_air(o: &mut PointOutput, a: &AirPoint, r: &Rates) {
    o.flight_level = a.flight_level;
    o.air_temperature_k = a.air_temperature_k;
    o.true_airspeed_m_s = r.true_airspeed_m_s;
    o.mach = r.true_airspeed_m_s / speed_of_sound_m_s(a.air_temperature_k);
    o.rate_of_climb_m_s = r.rate_of_climb_m_s;
    o.true_airspeed_rate_m_s2 = r.true_airspeed_rate_m_s2;
    o.tailwind_m_s = a.tailwind_m_s;
    o.tailwind_rate_m_s2 = r.tailwind_rate_m_s2;
}

/// Runs a whole trajectory held in memory; returns one output per sample and the summary.
pub fn run_trajectory(
    aircraft: &Aircraft,
    initial_mass_kg: f64,
    samples: impl IntoIterator<Item = Sample>,
    options: TrajectoryOptions,
) -> Result<(Vec<PointOutput>, Summary), ModelError> {
    let mut p = FlightProcessor::new(aircraft, initial_mass_kg, options)?;
    let mut out = Vec::new();
    for s in samples {
        p.push(s, ());
        while let Some((o, ())) = p.next_output() {
            out.push(o);
        }
    }
    p.finish();
    while let Some((o, ())) = p.next_output() {
        out.push(o);
    }
    Ok((out, p.summary().clone()))
}
