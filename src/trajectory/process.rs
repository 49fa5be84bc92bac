//! The streaming pipeline's driver: checks and air state per point, then the stages in
//! order, each its own struct owning its state:
//!
//! 1. time and gap bookkeeping (`timing::TimeBook`) and the garbage tests
//!    (`garbage`: altitude bursts, above the ceiling, below any flight speed), at push;
//! 2. the spike test (`spike::SpikeTest`) on the raw values of the neighbours;
//! 3. the rate of climb, then dV/dt and the wind rate (`rates::RateStage`, sliding
//!    sums over the smoothing window), on the points that passed;
//! 4. ground rows, touchdowns, ground stops and flights, the phase, the point model and
//!    the mass integration (`integrate::Integrator`), and the summary
//!    (`summary::FlightTotals`).
//!
//! Each stage looks half a window ahead of the previous one, so the processor holds
//! about two windows of points (plus any run of bridged points waiting for the next
//! good one, at most `MAX_PENDING_POINTS`, and a take-off roll waiting for its
//! lift-off), whatever the length of the record; results come out in input order.
//! The newest `MAX_FORWARD_GLITCH_ROWS` accepted points are not trusted until later ones
//! arrive, so that a short run of rows stamped ahead cannot make the points before it
//! look complete, and can still be taken out when the record comes back.

use super::air::{air_point, AirPoint};
use super::garbage::{BurstTest, SpeedFloor};
use super::input::{Sample, Speed};
use super::integrate::{Derived, Hint, Integrator};
use super::phases::Phase;
use super::rates::{Neighbour, RateStage};
use super::spike::SpikeTest;
use super::status::{BadData, BadPoint, Status};
use super::summary::Summary;
use super::timing::TimeBook;
use crate::aircraft::Aircraft;
use crate::error::ModelError;
use crate::flags::LimitFlags;
use crate::performance::ModelOptions;

mod replay;
pub use replay::Cleaned;

pub use super::spike::{
    SPIKE_FLIGHT_LEVEL, SPIKE_MAX_HALF_WINDOW_S, SPIKE_MIN_HALF_WINDOW_S, SPIKE_SCATTER_FACTOR,
    SPIKE_SPEED_M_S, SPIKE_WINDOW_INTERVALS,
};
pub use super::timing::{GAP_INTERVAL_FACTOR, GAP_MIN_S, MAX_ABS_TIME_S, TYPICAL_INTERVALS};

/// Default smoothing window, s (centred, ±15 s): chosen on the sample flight's noisy
/// 1 Hz record, see docs/flight.md.
pub const DEFAULT_SMOOTHING_WINDOW_S: f64 = 30.0;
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
    pub overall_efficiency_in_service: f64,
    pub fuel_flow_kg_s: f64,
    pub mass_kg: f64,
    /// Cumulative since the flight's initial mass (includes LTO fuel added before the
    /// record).
    pub fuel_burned_kg: f64,
    /// The flight the row belongs to: 1, 2, … (a record split at its ground stops).
    pub flight: u32,
    pub phase: Phase,
    pub limits: LimitFlags,
    pub status: Status,
}

impl PointOutput {
    pub(super) fn blank(time_s: f64, status: Status) -> Self {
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
            overall_efficiency_in_service: n,
            fuel_flow_kg_s: n,
            mass_kg: n,
            fuel_burned_kg: n,
            flight: 1,
            phase: Phase::Unknown,
            limits: LimitFlags::empty(),
            status,
        }
    }
}

/// A point waiting in the window for the stages.
pub(super) struct Entry<T> {
    pub tag: Option<T>,
    /// Own time if accepted, else the last accepted time before it (for windowing).
    pub t_order: f64,
    pub time_s: f64,
    pub air: Result<AirPoint, BadPoint>,
    /// The spike test's verdict, kept apart from `air`: the tests of the neighbours
    /// still see this point's raw values, so one verdict cannot cause the next.
    pub spike: Option<BadPoint>,
    /// Rate of climb, m/s (NaN until the second stage).
    pub rate_of_climb_m_s: f64,
    /// True airspeed for the dV/dt fit, m/s (NaN until known: from a horizontal speed
    /// it needs the rate of climb).
    pub true_airspeed_m_s: f64,
    pub after_gap: bool,
    /// Too few neighbours for the spike test.
    pub spike_unchecked: bool,
    /// What the row says about being on the ground.
    pub hint: Hint,
}

impl<T> Entry<T> {
    /// The air state if the point passed every test (a row the on-ground flag puts on
    /// the ground is not used for its neighbours: its altitude may be garbage).
    pub fn usable(&self) -> Option<&AirPoint> {
        match (&self.air, &self.spike) {
            (Ok(a), None) if !self.hint.on_ground_flag => Some(a),
            _ => None,
        }
    }

    /// The air state for the spike test's neighbours (raw, whatever their verdict).
    pub fn raw(&self) -> Option<&AirPoint> {
        match &self.air {
            Ok(a) if !self.hint.on_ground_flag => Some(a),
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

/// A first-in, first-out queue kept in one `Vec`: taking the front only moves a start
/// index, and the items let go of are removed in bulk once they are at least
/// `QUEUE_COMPACT_AT` and as many as the live ones (amortised O(1) per item, the buffer
/// keeps its capacity: no allocation per point). Unlike a `VecDeque` the live items
/// are one slice (`Deref`), so the stages index and iterate them without the ring's
/// wrap-around.
#[derive(Debug)]
pub(super) struct Queue<T> {
    items: Vec<T>,
    start: usize,
}

/// Items let go of at the front of a `Queue` before they are removed (and dropped).
const QUEUE_COMPACT_AT: usize = 512;
/// Room a `Queue` starts with: the let-go items before a compaction and as many live
/// ones, so that a flight's queue is allocated once rather than grown (and copied) by
/// doubling, which for many short flights (a fleet) cost more than the compactions.
const QUEUE_INITIAL_CAPACITY: usize = 2 * QUEUE_COMPACT_AT;

impl<T> Queue<T> {
    pub fn new() -> Self {
        Queue {
            items: Vec::with_capacity(QUEUE_INITIAL_CAPACITY),
            start: 0,
        }
    }

    pub fn push_back(&mut self, item: T) {
        if self.start >= QUEUE_COMPACT_AT && 2 * self.start >= self.items.len() {
            self.compact();
        }
        self.items.push(item);
    }

    /// Removes the items let go of (rare: once per `QUEUE_COMPACT_AT` items or more).
    #[cold]
    #[inline(never)]
    fn compact(&mut self) {
        self.items.drain(..self.start);
        self.start = 0;
    }

    pub fn front(&self) -> Option<&T> {
        self.first()
    }

    /// Lets go of the front item (dropped at the next compaction).
    pub fn pop_front(&mut self) {
        if self.start < self.items.len() {
            self.start += 1;
        }
    }
}

impl<T> std::ops::Deref for Queue<T> {
    type Target = [T];

    fn deref(&self) -> &[T] {
        &self.items[self.start..]
    }
}

impl<T> std::ops::DerefMut for Queue<T> {
    fn deref_mut(&mut self) -> &mut [T] {
        &mut self.items[self.start..]
    }
}

/// The points waiting for the stages, oldest first, and how far each stage has got.
pub(super) struct Window<T> {
    pub queue: Queue<Entry<T>>,
    /// Input index of `queue[0]`.
    pub base: u64,
    /// The first index not yet spike-tested, without a rate of climb, without rates.
    pub next_spike: u64,
    pub next_vertical: u64,
    pub next_derive: u64,
}

impl<T> Window<T> {
    pub fn end(&self) -> u64 {
        self.base + self.queue.len() as u64
    }

    pub fn entry(&self, index: u64) -> &Entry<T> {
        &self.queue[(index - self.base) as usize]
    }

    pub fn entry_mut(&mut self, index: u64) -> &mut Entry<T> {
        &mut self.queue[(index - self.base) as usize]
    }

    /// The entries from index `from` (at least `base`) up to `to` (at most `end`),
    /// empty if none: one slice, so a loop over them needs no index checks.
    pub fn entries(&self, from: u64, to: u64) -> &[Entry<T>] {
        let live: &[Entry<T>] = &self.queue;
        let lo = from.saturating_sub(self.base) as usize;
        let hi = (to.saturating_sub(self.base) as usize).min(live.len());
        live.get(lo..hi).unwrap_or(&[])
    }
}

/// Processes a trajectory point by point. Push samples in order, take results with
/// `next_output`, call `finish` after the last sample, then read `summary`.
pub struct FlightProcessor<'a, T> {
    aircraft: &'a Aircraft,
    options: TrajectoryOptions,
    half_s: f64,
    window: Window<T>,
    times: TimeBook,
    bursts: BurstTest,
    speed_floor: SpeedFloor,
    spikes: SpikeTest,
    rates: RateStage,
    integrator: Integrator<'a, T>,
    finished: bool,
    /// The points handed to the integration, when kept (`replay`).
    tape: Option<Cleaned>,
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
        let spikes = SpikeTest::new(w);
        Ok(FlightProcessor {
            aircraft,
            options,
            half_s: 0.5 * w,
            window: Window {
                queue: Queue::new(),
                base: 0,
                next_spike: 0,
                next_vertical: 0,
                next_derive: 0,
            },
            times: TimeBook::new(w),
            bursts: BurstTest::default(),
            speed_floor: SpeedFloor::new(aircraft),
            integrator: Integrator::new(aircraft, initial_mass_kg, options, spikes.min_half_s),
            spikes,
            rates: RateStage::new(w),
            finished: false,
            tape: None,
        })
    }

    /// Adds the next sample; `tag` comes back with its result (e.g. the input row).
    pub fn push(&mut self, sample: Sample, tag: T) {
        self.integrator.count_row();
        let t = sample.time_s;
        let verdict = self.times.accept(t, &mut self.window);
        let hint = Hint {
            on_ground_flag: sample.on_ground == Some(true),
            no_altitude: sample.flight_level.is_nan(),
            speed: match sample.speed {
                Speed::Mach(v)
                | Speed::TrueAirspeed(v)
                | Speed::CalibratedAirspeed(v)
                | Speed::Ground(v) => v,
            },
        };
        let mut air = verdict
            .check
            .and_then(|()| air_point(&sample, self.options.model.constant_gravity));
        // On the ground by the flag, the altitude is not tested (nor used); only rows valid
        // otherwise can be trusted for the burst test. (The state is judged where it
        // lies, not moved in and out of another result.)
        let mut true_airspeed_m_s = f64::NAN;
        if let Ok(a) = &air {
            let bad = if hint.on_ground_flag {
                None
            } else {
                self.bursts.check(t, a.flight_level).or_else(|| {
                    self.speed_floor
                        .check(self.aircraft, a, sample.wind.is_none())
                })
            };
            match bad {
                Some(bad) => air = Err(bad),
                None if !a.horizontal => true_airspeed_m_s = a.speed_m_s,
                None => {}
            }
        }
        self.window.queue.push_back(Entry {
            tag: Some(tag),
            t_order: verdict.t_order,
            time_s: t,
            air,
            spike: None,
            rate_of_climb_m_s: f64::NAN,
            true_airspeed_m_s,
            after_gap: verdict.after_gap,
            spike_unchecked: false,
            hint,
        });
        self.advance(false);
    }

    /// The next result in input order, when it is ready.
    pub fn next_output(&mut self) -> Option<(PointOutput, T)> {
        self.integrator.next_output()
    }

    /// Processes everything still waiting and closes the summary.
    pub fn finish(&mut self) {
        if self.finished {
            return;
        }
        self.advance(true);
        self.integrator.finish();
        self.finished = true;
    }

    /// Points held inside (windows, a take-off roll, a bridged run, ready results):
    /// bounded by the window and `MAX_PENDING_POINTS`, not by the record's length.
    pub fn buffered_points(&self) -> usize {
        self.window.queue.len() + self.integrator.buffered_points()
    }

    /// The summary (complete after `finish`).
    pub fn summary(&self) -> &Summary {
        self.integrator.summary()
    }

    /// The spike test without its AVX2 copy (`SpikeTest::portable`).
    #[cfg(test)]
    pub(super) fn with_portable_spike_test(mut self) -> Self {
        self.spikes.portable();
        self
    }

    /// The rate stages without their shared line (`RateStage::unshared`).
    #[cfg(test)]
    pub(super) fn with_separate_rate_lines(mut self) -> Self {
        self.rates.unshared();
        self
    }

    /// Whether every point up to half a window after `t` has passed the stage that
    /// `next` is the first index not yet through: the first one waiting is beyond, or
    /// all have passed and no later point can come within (`horizon`: the trusted time).
    fn done_beyond(&self, next: u64, t: f64, horizon: f64) -> bool {
        if next < self.window.end() {
            self.window.entry(next).t_order > t + self.half_s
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
        let recent = &self.times.recent;
        self.spikes
            .follow(recent.typical_interval_s().unwrap_or(0.0));
        // The newest accepted points may be stamped ahead: trust the time before them,
        // and leave them and everything after them untouched.
        let (horizon, untrusted_from) = if finishing {
            (f64::INFINITY, u64::MAX)
        } else {
            let k = MAX_FORWARD_GLITCH_ROWS;
            (
                recent.newest(k).map_or(f64::NEG_INFINITY, |a| a.time_s),
                recent
                    .newest(k - 1)
                    .or_else(|| recent.newest(recent.len.saturating_sub(1)))
                    .map_or(u64::MAX, |a| a.index),
            )
        };
        // Spike test: the raw neighbours up to half its window ahead.
        while self.window.next_spike < self.window.end() {
            let i = self.window.next_spike;
            let e = self.window.entry(i);
            if i >= untrusted_from || (e.air.is_ok() && e.t_order + self.spikes.half_s >= horizon) {
                break;
            }
            if e.raw().is_some() {
                self.spikes.test(&mut self.window, i);
            }
            self.window.next_spike += 1;
        }
        // Rate of climb: every point within half a window ahead has been spike-tested
        // (and, if the window is too short for a fit, the next usable point, for the
        // secant).
        while self.window.next_vertical < self.window.next_spike {
            let i = self.window.next_vertical;
            let e = self.window.entry(i);
            if e.usable().is_some()
                && !finishing
                && (!self.done_beyond(self.window.next_spike, e.t_order, horizon)
                    || !self
                        .rates
                        .secant_ready(&self.window, i, self.window.next_spike, |_| true))
            {
                break;
            }
            if let Some(a) = e.usable() {
                let (roc, tas) = self.rates.vertical(&self.window, i, a);
                let e = self.window.entry_mut(i);
                e.rate_of_climb_m_s = roc;
                e.true_airspeed_m_s = tas;
            }
            self.window.next_vertical += 1;
        }
        // dV/dt and wind rate: every point within half a window ahead has its true
        // airspeed (from a horizontal speed, after the rate of climb: one more stage).
        while self.window.next_derive < self.window.next_vertical {
            let i = self.window.next_derive;
            let e = self.window.entry(i);
            let ahead = match e.usable() {
                Some(a) if a.horizontal => self.window.next_vertical,
                _ => self.window.next_spike,
            };
            let has_tas = |e: &Entry<T>| e.true_airspeed_m_s.is_finite();
            if e.usable().is_some()
                && !finishing
                && (!self.done_beyond(ahead, e.t_order, horizon)
                    || !self.rates.secant_ready(
                        &self.window,
                        i,
                        self.window.next_vertical,
                        has_tas,
                    ))
            {
                break;
            }
            let rates = e.usable().map(|a| self.rates.rates(&self.window, i, a));
            self.window.next_derive += 1;
            let e = self.window.entry_mut(i);
            // Each entry is passed on exactly once (the index only moves forward).
            let Some(tag) = e.tag.take() else {
                continue;
            };
            let d = Derived {
                tag,
                time_s: e.time_s,
                air: e.verdict(),
                rates,
                after_gap: e.after_gap,
                spike_unchecked: e.spike_unchecked && e.usable().is_some(),
                hint: e.hint,
            };
            if let Some(tape) = &mut self.tape {
                tape.record(self.window.end(), &d);
            }
            self.integrator.route(d);
        }
        // Drop what no later window can reach (the spike test's is the widest).
        let w = &mut self.window;
        let t_ref = if w.next_derive < w.end() {
            w.entry(w.next_derive).t_order
        } else {
            self.times.last_time().unwrap_or(f64::NEG_INFINITY)
        };
        while w.base < w.next_derive {
            let front = &w.queue[0];
            if front.t_order >= t_ref - self.spikes.half_s && front.air.is_ok() {
                break;
            }
            if let Some(a) = front.usable() {
                self.rates.dropped_good = Some(Neighbour::of(front, a));
            }
            w.queue.pop_front();
            w.base += 1;
        }
    }
}

/// Every output of `p` for `samples` pushed in order, and the summary (for the tests
/// that compare two ways of processing the same record).
#[cfg(test)]
pub(super) fn run_all(
    mut p: FlightProcessor<'_, ()>,
    samples: &[Sample],
) -> (Vec<PointOutput>, Summary) {
    let mut out = Vec::new();
    for s in samples {
        p.push(*s, ());
        while let Some((o, ())) = p.next_output() {
            out.push(o);
        }
    }
    p.finish();
    while let Some((o, ())) = p.next_output() {
        out.push(o);
    }
    (out, p.summary().clone())
}

/// Whether a bad point's reason is about its time (its time cannot be used).
pub(super) fn is_time_reason(bad: &BadPoint) -> bool {
    matches!(
        bad.reason,
        BadData::InvalidTime | BadData::DuplicateTime | BadData::TimeNotMonotonic
    )
}

/// Runs a whole trajectory held in memory; returns one output per sample and the summary.
pub fn run_trajectory(
    aircraft: &Aircraft,
    initial_mass_kg: f64,
    samples: impl IntoIterator<Item = Sample>,
    options: TrajectoryOptions,
) -> Result<(Vec<PointOutput>, Summary), ModelError> {
    let mut p = FlightProcessor::new(aircraft, initial_mass_kg, options)?;
    let samples = samples.into_iter();
    let mut out = Vec::with_capacity(samples.size_hint().0);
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
