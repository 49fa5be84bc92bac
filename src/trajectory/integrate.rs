//! The integration stage: ground rows and touchdowns, the take-off roll, ground stops
//! and flights, the phase, the point model, the envelope and the mass integration.
//!
//! **Ground rows.** A row is on the ground when its airspeed is below 50 m/s (as
//! always), when the source's on-ground flag says so (its altitude and speed are then
//! not used: surface rows carry stale or garbage values), when it has no altitude and
//! follows a ground row or a touchdown (an airborne point near the field, not
//! climbing) — or starts a flight whose first point is on the ground or taking off —,
//! and, after a touchdown, when its speed still repeats the speed of the first ground
//! row exactly (a ground speed gone stale: ADS-B exports repeat the last airborne
//! value through the taxi).
//!
//! **Flights.** After a landing, a ground stop — on the ground for `GROUND_STOP_S`, or
//! an interval of `GROUND_STOP_S` that starts on or near the ground — makes the next
//! departure a new flight: it starts again at the initial mass, with its own phases
//! and summary. The stop itself burns no fuel (not even with `taxi_fuel`: the aircraft
//! is parked). An interval longer than `MAX_FLIGHT_INTERVAL_S` always starts a new
//! flight. Airborne gaps (coverage holes) are bridged as before: the aircraft flew.

use super::air::AirPoint;
use super::input::Vertical;
use super::phases::{is_climbing, is_descending, Phase, PhaseTracker, GROUND_SPEED_LIMIT_M_S};
use super::process::{
    is_time_reason, PointOutput, TrajectoryOptions, LONG_INTERVAL_S, MASS_FLOOR_FRACTION,
    MAX_INTEGRATION_STEP_S, MAX_PENDING_POINTS, ROLL_MIN_ACCELERATION_M_S2,
};
use super::rates::Rates;
use super::spike::{SPIKE_MAX_HALF_WINDOW_S, SPIKE_WINDOW_INTERVALS};
use super::status::{lto_token, BadData, BadPoint, Detail, GroundReason, Status, StatusKind};
use super::summary::{
    ground_map, phase_map, reason_map, FlightCounts, FlightStart, FlightSummary, Summary, Totals,
};
use crate::aircraft::Aircraft;
use crate::atmosphere::{isa_temperature_k, speed_of_sound_m_s};
use crate::constants::G_ISA_M_S2;
use crate::error::{MessageValue, ModelError};
use crate::flags::{LimitFlags, ModelFlags};
use crate::integration::{
    end_point_limits, gravity_lanes, integrate_checked, integrate_prepared_chain,
    integrate_prepared_interval, interpolate_state, prepare_lanes, ChainInterval, ChainLanes,
};
use crate::lanes::{GravityLanes, PointLanes, PreparedLanes, StateLanes, LANES};
use crate::limits::check_state;
use crate::lto::{mode_fuel_flow_kg_s, mode_thrust_n, LtoMode, APPROACH, CLIMB_OUT, TAKE_OFF};
use crate::performance::{
    evaluate, evaluate_checked, AirTemperature, FlightState, PointResult,
    CLEAN_CONFIGURATION_MIN_FL,
};
use crate::point::{
    check_mass, check_point, check_point_except_mass_and_gravity, CheckedExceptGravity,
    CheckedPoint,
};
use std::collections::VecDeque;

/// Longest stretch of accelerating ground points held while waiting for the lift-off;
/// longer, and they are taxi, s.
const ROLL_MAX_S: f64 = 90.0;
/// On the ground this long after a landing (or an interval this long that starts on
/// or near the ground), the next departure is a new flight, s. Taxi-in and taxi-out
/// together are shorter at most airports only when the aircraft turns round at once;
/// a turnaround takes 25 minutes or more.
pub const GROUND_STOP_S: f64 = 600.0;
/// Longest interval within one flight, s: no aircraft is in the air for a day, so a
/// longer interval always starts a new flight.
pub const MAX_FLIGHT_INTERVAL_S: f64 = 86_400.0;
/// A touchdown is near the field: within this many flight levels above the field
/// level when the record has one (the flight level of its latest ground row with an
/// altitude, or of its latest lift-off), and below `TOUCHDOWN_MAX_FL` otherwise.
pub const TOUCHDOWN_ABOVE_FIELD_FL: f64 = 5.0;
pub const TOUCHDOWN_MAX_FL: f64 = 10.0;
/// Share of a flight's rows bridged above which the summary warns.
pub const BRIDGED_SHARE_WARNING: f64 = 0.2;

/// What a row says about being on the ground, besides its air state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Hint {
    /// The source's on-ground flag is set.
    pub on_ground_flag: bool,
    /// The altitude cell is empty or unreadable.
    pub no_altitude: bool,
    /// The speed as given (SI or Mach; NaN when missing), for the stale-speed test.
    pub speed: f64,
}

/// A point with its derived rates, on its way to the integration.
pub(super) struct Derived<T> {
    pub tag: T,
    pub time_s: f64,
    pub air: Result<AirPoint, BadPoint>,
    pub rates: Option<Rates>,
    pub after_gap: bool,
    pub spike_unchecked: bool,
    pub hint: Hint,
}

impl<T> Derived<T> {
    /// The same point with another tag (the replay keeps the points without their
    /// tags and gives each back its row's).
    pub fn with_tag<U>(&self, tag: U) -> Derived<U> {
        Derived {
            tag,
            time_s: self.time_s,
            air: self.air,
            rates: self.rates,
            after_gap: self.after_gap,
            spike_unchecked: self.spike_unchecked,
            hint: self.hint,
        }
    }

    /// A ground point accelerating like a take-off roll.
    fn is_roll_candidate(&self) -> bool {
        !self.hint.on_ground_flag
            && matches!((&self.air, &self.rates), (Ok(_), Some(r))
            if r.true_airspeed_m_s < GROUND_SPEED_LIMIT_M_S
                && r.roll_acceleration_m_s2 >= ROLL_MIN_ACCELERATION_M_S2)
    }
}

/// Points whose states are prepared together: each brings its own state and the
/// midpoint of the interval that ends at it, so a window fills the lanes once.
const WINDOW_POINTS: usize = LANES / 2;

/// What the window prepared for one point (`Integrator::run_window`): the lanes of
/// `Integrator::prepared` that hold its state and its interval's midpoint.
#[derive(Debug, Clone, Copy)]
struct Ahead {
    /// The point's state (`point_state`), checked but for the mass and g_n, and its
    /// lane; its g_n (`gravity_lanes`).
    end: Option<(CheckedExceptGravity, usize)>,
    gravity_m_s2: f64,
    /// The place in the order of the point whose state the midpoint was
    /// interpolated from (the previous one), and the midpoint's lane. A clean anchor
    /// at that place has that state but for its mass: both are `point_state` of that
    /// row's air state and rates (a point whose air state is replaced, `ground_air`,
    /// is a ground point).
    mid: Option<(u64, usize)>,
    /// The RK4 step of the interval that ends here, integrated with the window's other
    /// intervals (`Integrator::predict_window`): valid for an interval that starts
    /// where the prediction did.
    predicted: Option<Predicted>,
}

/// The interval's step from `integration::integrate_prepared_chain`, its end point in
/// lane `end` of `Integrator::chain`'s `end_points`.
#[derive(Debug, Clone, Copy)]
struct Predicted {
    /// The start the chain assumed: the previous point's mass and fuel flow.
    start_mass_kg: f64,
    start_fuel_flow_kg_s: f64,
    final_mass_kg: f64,
}

/// The flight state of a point from its air state and rates, at `mass_kg`.
#[inline]
fn point_state(a: &AirPoint, r: &Rates, mass_kg: f64) -> FlightState {
    FlightState {
        mass_kg,
        mach: r.true_airspeed_m_s / speed_of_sound_m_s(a.air_temperature_k),
        flight_level: a.flight_level,
        temperature: a.temperature,
        rate_of_climb_m_s: r.rate_of_climb_m_s,
        true_airspeed_rate_m_s2: r.true_airspeed_rate_m_s2,
        tailwind_m_s: a.tailwind_m_s,
        tailwind_rate_m_s2: r.tailwind_rate_m_s2,
        latitude_deg: a.latitude_deg,
        ground_track: a.ground_track,
    }
}

/// Whether two states are the same but perhaps for their masses.
#[inline]
fn same_but_mass(a: &FlightState, b: &FlightState) -> bool {
    FlightState {
        mass_kg: b.mass_kg,
        ..*a
    } == *b
}

/// What a clean point's row and the cruise means keep of the point model at the
/// point's mass, and the envelope (`limits::check_envelope`, relaxed): taken from a
/// `PointResult`, or straight from the lanes that hold the chain's end points.
#[derive(Debug, Clone, Copy)]
struct Evaluated {
    lift_coefficient: f64,
    drag_coefficient: f64,
    lift_to_drag: f64,
    thrust_n: f64,
    overall_efficiency_in_service: f64,
    fuel_flow_kg_s: f64,
    flags: ModelFlags,
    limits: LimitFlags,
}

impl Evaluated {
    /// Of the point model's result `p` at `state` (whose mass is not read).
    #[inline]
    fn of(aircraft: &Aircraft, state: &FlightState, p: &PointResult) -> Self {
        Evaluated {
            lift_coefficient: p.lift_coefficient,
            drag_coefficient: p.drag_coefficient,
            lift_to_drag: p.lift_to_drag,
            thrust_n: p.thrust_n,
            overall_efficiency_in_service: p.overall_efficiency_in_service,
            fuel_flow_kg_s: p.fuel_flow_kg_s,
            flags: p.flags,
            limits: check_state(aircraft, state, p, true),
        }
    }

    /// `Self::of` lane `k`'s `PointLanes::result`, without building it; `limits`: its
    /// envelope, computed with the other lanes' (`integration::end_point_limits`).
    #[inline]
    fn of_lane(l: &PointLanes<LANES>, k: usize, limits: LimitFlags) -> Self {
        Evaluated {
            lift_coefficient: l.lift_coefficient[k],
            drag_coefficient: l.drag_coefficient[k],
            lift_to_drag: l.lift_to_drag[k],
            thrust_n: l.thrust_n[k],
            overall_efficiency_in_service: l.overall_efficiency_in_service[k],
            fuel_flow_kg_s: l.fuel_flow_kg_s[k],
            flags: ModelFlags(l.flags[k]),
            limits,
        }
    }
}

/// How the fuel flow of an integrated point is found.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Clean,
    Lto(LtoMode),
    Ground,
}

/// The last integrated point.
#[derive(Debug, Clone, Copy)]
struct Anchor {
    /// The point's place in the order of the points integrated (`Integrator::seq`).
    seq: u64,
    time_s: f64,
    mass_kg: f64,
    kind: Kind,
    fuel_flow_kg_s: f64,
    phase: Phase,
    flight_level: f64,
    rate_of_climb_m_s: f64,
    /// (η_o, L/D, ṁ) of a computed cruise point, for the cruise means.
    cruise: Option<(f64, f64, f64)>,
}

impl Anchor {
    /// On the ground, or airborne below FL 30 and not climbing (an approach, a landing).
    fn near_ground(&self) -> bool {
        self.phase == Phase::Ground
            || (self.flight_level < CLEAN_CONFIGURATION_MIN_FL
                && !is_climbing(self.rate_of_climb_m_s))
    }
}

/// The flight under way: its totals, counts and ground state.
#[derive(Debug, Default)]
struct Flight {
    number: u32,
    start: FlightStart,
    totals: Totals,
    counts: FlightCounts,
    lto_added_fuel_kg: f64,
    lto_added_time_s: f64,
    /// A non-ground point has been integrated.
    airborne: bool,
    /// Time of the first ground point after the latest airborne one.
    ground_since_s: Option<f64>,
    /// A ground stop after a landing: the next departure is a new flight.
    stopped: bool,
}

/// Integrates the points in order, one flight after the other.
pub(super) struct Integrator<'a, T> {
    aircraft: &'a Aircraft,
    options: TrajectoryOptions,
    initial_mass_kg: f64,
    mass_floor_kg: f64,
    spike_min_half_s: f64,
    /// Accelerating ground points (and anything after them) waiting to see whether a
    /// lift-off follows, with their places in the order.
    held: Vec<(Derived<T>, u64)>,
    /// The points waiting for their states to be prepared together (`run_window`);
    /// the first one's place in the order is `window_seq`.
    window: Vec<Derived<()>>,
    /// The tags of the window's points (apart, so that the points are read in place).
    window_tags: Vec<T>,
    window_seq: u64,
    /// What `run_window` prepared for the window's points (a buffer kept for its
    /// capacity), and the lanes.
    ahead: Vec<Ahead>,
    prepared: Box<PreparedLanes<LANES>>,
    states: Box<StateLanes<LANES>>,
    /// The window's intervals integrated together (`predict_window`), and the
    /// envelope of each end point it integrated (relaxed, as `check_state` in
    /// `Evaluated::of`).
    chain: Box<ChainLanes>,
    end_limits: [LimitFlags; WINDOW_POINTS],
    /// The state of the latest point the window saw, with its place and time, for the
    /// midpoint of the next interval.
    last_state: Option<(u64, f64, FlightState)>,
    tracker: PhaseTracker,
    anchor: Option<Anchor>,
    /// The checked state of a clean anchor at its mass: the start of the next RK4 step,
    /// whose first stage is its `fuel_flow_kg_s` (kept apart from the anchor, which is
    /// copied often).
    anchor_checked: Option<CheckedPoint>,
    pending: Vec<(PointOutput, T)>,
    out: VecDeque<(PointOutput, T)>,
    departure_start_s: Option<f64>,
    last_phase: Option<Phase>,
    /// The speed of the first ground row after a touchdown while it repeats (NaN once
    /// it has changed).
    frozen_speed: f64,
    /// Flight level of the field: of the latest ground row with an altitude or lift-off.
    field_level: Option<f64>,
    flight: Flight,
    /// Totals over the finished flights.
    all: Totals,
    bridged: [u64; BadData::ALL.len()],
    ground: [u64; GroundReason::ALL.len()],
    summary: Summary,
}

impl<'a, T> Integrator<'a, T> {
    pub fn new(
        aircraft: &'a Aircraft,
        initial_mass_kg: f64,
        options: TrajectoryOptions,
        spike_min_half_s: f64,
    ) -> Self {
        let mtom = aircraft.mtom_kg;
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
        Integrator {
            aircraft,
            options,
            initial_mass_kg,
            mass_floor_kg: MASS_FLOOR_FRACTION * mtom,
            spike_min_half_s,
            held: Vec::new(),
            window: Vec::with_capacity(WINDOW_POINTS),
            window_tags: Vec::with_capacity(WINDOW_POINTS),
            window_seq: 0,
            ahead: Vec::with_capacity(WINDOW_POINTS),
            prepared: Box::new(PreparedLanes {
                outputs: crate::lanes::PointLanes::zeroed(),
                terms: crate::lanes::PreparedTerms::zeroed(),
            }),
            states: Box::new(StateLanes::zeroed()),
            chain: Box::new(ChainLanes::zeroed()),
            end_limits: [LimitFlags::empty(); WINDOW_POINTS],
            last_state: None,
            tracker: PhaseTracker::default(),
            anchor: None,
            anchor_checked: None,
            pending: Vec::new(),
            out: VecDeque::new(),
            departure_start_s: None,
            last_phase: None,
            frozen_speed: f64::NAN,
            field_level: None,
            flight: Flight {
                number: 1,
                ..Flight::default()
            },
            all: Totals::default(),
            bridged: [0; BadData::ALL.len()],
            ground: [0; GroundReason::ALL.len()],
            summary,
        }
    }

    pub fn count_row(&mut self) {
        self.summary.points += 1;
    }

    pub fn next_output(&mut self) -> Option<(PointOutput, T)> {
        self.out.pop_front()
    }

    pub fn buffered_points(&self) -> usize {
        self.window.len() + self.held.len() + self.pending.len() + self.out.len()
    }

    pub fn summary(&self) -> &Summary {
        &self.summary
    }

    /// Takes the next point: into the window, which goes on (`run_window`) when full.
    pub fn route(&mut self, d: Derived<T>) {
        self.window.push(d.with_tag(()));
        self.window_tags.push(d.tag);
        if self.window.len() == WINDOW_POINTS {
            self.run_window();
        }
    }

    /// Prepares the states of the window's points and their intervals' midpoints
    /// together in the lanes (the part of the point model that does not depend on the
    /// mass, `prepare_lanes`), then routes the points in order. The preparation is a
    /// guess at what the integration will need: a point that turns out to be on the
    /// ground, or an interval that does not start at the point before, simply does not
    /// use it (`commit` checks that the states are those it prepared).
    fn run_window(&mut self) {
        let opts = self.options.model;
        let mut ahead = std::mem::take(&mut self.ahead);
        ahead.clear();
        // The window's states checked but for their masses and g_n, which is computed
        // for all lanes at once below (`gravity_lanes`).
        // Ends in lanes `0..WINDOW_POINTS` (in order), midpoints in the others: the
        // chain then finishes its end points in those lanes alone.
        let mut gravity = GravityLanes::zeroed();
        let (mut end_lanes, mut mid_lanes) = (0, WINDOW_POINTS);
        for (i, d) in self.window.iter().enumerate() {
            let seq = self.window_seq + i as u64;
            ahead.push(Ahead {
                end: None,
                gravity_m_s2: f64::NAN,
                mid: None,
                predicted: None,
            });
            let end = match (&d.air, &d.rates) {
                (Ok(a), Some(r))
                    if !d.hint.on_ground_flag
                        && r.true_airspeed_m_s >= GROUND_SPEED_LIMIT_M_S
                        && !(self.options.lto && a.flight_level < CLEAN_CONFIGURATION_MIN_FL) =>
                {
                    check_point_except_mass_and_gravity(&point_state(a, r, self.initial_mass_kg))
                        .ok()
                }
                _ => None,
            };
            let Some(c) = end else {
                continue;
            };
            // The state of the point before, when it has one (the window's, or the
            // last one of the window before).
            let prev = match i {
                0 => self.last_state.as_ref().map(|(s, t, x)| (*s, *t, x)),
                _ => ahead[i - 1]
                    .end
                    .as_ref()
                    .map(|(p, _)| (seq - 1, self.window[i - 1].time_s, p.state())),
            };
            let mut mid = None;
            if let Some((prev_seq, prev_time_s, prev)) = prev {
                let dt = d.time_s - prev_time_s;
                if prev_seq + 1 == seq && dt > 0.0 && dt <= MAX_INTEGRATION_STEP_S {
                    let m = interpolate_state(prev, c.state(), 0.5, c.state().mass_kg);
                    if let Ok(m) = check_point_except_mass_and_gravity(&m) {
                        self.states
                            .set(mid_lanes, m.point_ignoring_mass_and_gravity());
                        m.set_gravity_lane(&mut gravity, mid_lanes, &opts);
                        mid = Some((prev_seq, mid_lanes));
                        mid_lanes += 1;
                    }
                }
            }
            self.states
                .set(end_lanes, c.point_ignoring_mass_and_gravity());
            c.set_gravity_lane(&mut gravity, end_lanes, &opts);
            let x = &mut ahead[i];
            x.mid = mid;
            x.end = Some((c, end_lanes));
            end_lanes += 1;
        }
        // The window's last state, for the first midpoint of the next one.
        self.last_state = match (ahead.last(), self.window.last()) {
            (
                Some(Ahead {
                    end: Some((c, _)), ..
                }),
                Some(d),
            ) => Some((
                self.window_seq + ahead.len() as u64 - 1,
                d.time_s,
                *c.state(),
            )),
            _ => None,
        };
        if end_lanes > 0 {
            gravity_lanes(&gravity, &mut self.states.gravity_m_s2);
            for x in ahead.iter_mut() {
                if let Some((_, k)) = x.end {
                    x.gravity_m_s2 = self.states.gravity_m_s2[k];
                }
            }
            // Unused lanes compute on a valid state (every midpoint has its end).
            for k in (end_lanes..WINDOW_POINTS).chain(mid_lanes..LANES) {
                self.states.copy_lane(0, k);
            }
            prepare_lanes(self.aircraft, &opts, &self.states, &mut self.prepared);
            self.predict_window(&mut ahead);
        }
        // Read in place, then cleared: the buffers keep their capacity.
        let mut window = std::mem::take(&mut self.window);
        let mut tags = std::mem::take(&mut self.window_tags);
        for (i, (d, tag)) in window.iter().zip(tags.drain(..)).enumerate() {
            let seq = self.window_seq + i as u64;
            self.route_now(d, tag, seq, &ahead[i]);
        }
        window.clear();
        self.window_seq += ahead.len() as u64;
        self.window = window;
        self.window_tags = tags;
        self.ahead = ahead;
    }

    /// Integrates the window's intervals together (`integrate_prepared_chain`) from the
    /// anchor, for the points that will turn out to be clean points integrated one
    /// after the other (most are): the run of leading points with a prepared midpoint
    /// and end. `commit` takes a point's step when its interval starts where the
    /// chain's did (the same mass and fuel flow, bit for bit), which holds exactly when
    /// every point before it in the window took its own; any other point (ground, LTO,
    /// the roll, a bridged run, the mass floor) is integrated as before and the rest
    /// of the window with it.
    fn predict_window(&mut self, ahead: &mut [Ahead]) {
        let Some(an) = self.anchor else {
            return;
        };
        if an.kind != Kind::Clean || self.anchor_checked.is_none() || an.seq + 1 != self.window_seq
        {
            return;
        }
        let mut intervals = [ChainInterval {
            mid: 0,
            end: 0,
            duration_s: 0.0,
        }; WINDOW_POINTS];
        let mut n = 0;
        let mut t0 = an.time_s;
        for (x, d) in ahead.iter().zip(&self.window) {
            let (Some((_, end)), Some((_, mid))) = (x.end, x.mid) else {
                break;
            };
            intervals[n] = ChainInterval {
                mid,
                end,
                duration_s: d.time_s - t0,
            };
            t0 = d.time_s;
            n += 1;
        }
        let mut final_mass_kg = [0.0; WINDOW_POINTS];
        let done = integrate_prepared_chain(
            self.aircraft,
            &self.options.model,
            &self.prepared,
            &intervals[..n],
            an.mass_kg,
            an.fuel_flow_kg_s,
            self.mass_floor_kg,
            &mut self.chain,
            &mut final_mass_kg,
        );
        if done > 0 {
            self.end_limits = end_point_limits(self.aircraft, &self.states, &self.chain, true);
        }
        let (mut m, mut f) = (an.mass_kg, an.fuel_flow_kg_s);
        for i in 0..done {
            ahead[i].predicted = Some(Predicted {
                start_mass_kg: m,
                start_fuel_flow_kg_s: f,
                final_mass_kg: final_mass_kg[i],
            });
            m = final_mass_kg[i];
            f = self.chain.end_points.fuel_flow_kg_s[intervals[i].end];
        }
    }

    /// Holds a possible take-off roll until the lift-off (or its absence) shows what it
    /// was; everything else goes straight to the integration.
    /// `ahead`: what the window prepared for the point.
    fn route_now(&mut self, d: &Derived<()>, tag: T, seq: u64, ahead: &Ahead) {
        let candidate = d.is_roll_candidate();
        if self.held.is_empty() && !candidate {
            return self.commit(d, tag, false, seq, Some(ahead));
        }
        match (&d.air, &d.rates) {
            (Ok(_), Some(r)) if !candidate && !d.hint.on_ground_flag => {
                let lift_off = r.true_airspeed_m_s >= GROUND_SPEED_LIMIT_M_S;
                self.release_held(lift_off);
                self.commit(d, tag, false, seq, Some(ahead));
            }
            _ => {
                // A candidate, or a bad point within the roll.
                let t0 = self.held.first().map_or(d.time_s, |h| h.0.time_s);
                let too_long = d.time_s - t0 > ROLL_MAX_S || self.held.len() >= MAX_PENDING_POINTS;
                self.held.push((d.with_tag(tag), seq));
                if too_long {
                    self.release_held(false);
                }
            }
        }
    }

    /// Integrates the held points: the accelerating ones as the take-off roll if
    /// `roll`, as ground points otherwise.
    fn release_held(&mut self, roll: bool) {
        // Drained in place: the buffer keeps its capacity (no allocation per roll).
        let mut held = std::mem::take(&mut self.held);
        for (d, seq) in held.drain(..) {
            let is_roll = roll && d.is_roll_candidate();
            // (Ground points: nothing was prepared for them.)
            let plain = d.with_tag(());
            self.commit(&plain, d.tag, is_roll, seq, None);
        }
        self.held = held;
    }

    /// Hands a finished row out, counting it for the record and its flight.
    #[inline(always)]
    fn emit(&mut self, mut o: PointOutput, tag: T) {
        o.flight = self.flight.number;
        let s = &mut self.summary;
        let c = &mut self.flight.counts;
        c.points += 1;
        match o.status.kind {
            StatusKind::Ok => {
                s.points_computed += 1;
                c.computed += 1;
            }
            StatusKind::Lto(_) => {
                s.points_lto += 1;
                c.lto += 1;
            }
            StatusKind::Ground => {
                s.points_ground += 1;
                c.ground += 1;
                if let Some(g) = o.status.ground {
                    self.ground[g as usize] += 1;
                }
            }
            StatusKind::Filtered => {
                s.points_filtered += 1;
                c.filtered += 1;
            }
            StatusKind::Bridged(b) => {
                s.points_bridged += 1;
                c.bridged += 1;
                self.bridged[b as usize] += 1;
            }
        }
        if o.status.spike_unchecked {
            s.points_spike_unchecked += 1;
        }
        if !o.limits.is_empty() {
            s.points_outside_envelope += 1;
        }
        if o.status.mass_floor {
            s.points_at_mass_floor += 1;
        }
        if o.status.long_interval {
            s.long_intervals += 1;
        }
        self.out.push_back((o, tag));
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
    /// airborne: all of take-off, and the share of climb-out below the first point;
    /// never more fuel than the initial mass has above the mass floor.
    fn missing_departure(&self, flight_level: f64) -> (f64, f64) {
        let share = (flight_level / CLEAN_CONFIGURATION_MIN_FL).clamp(0.0, 1.0);
        let t_climb = CLIMB_OUT.time_s * share;
        let fuel = self.lto_fuel_flow(&TAKE_OFF) * TAKE_OFF.time_s
            + self.lto_fuel_flow(&CLIMB_OUT) * t_climb;
        let fuel = fuel.min(self.initial_mass_kg - self.mass_floor_kg).max(0.0);
        (fuel, TAKE_OFF.time_s + t_climb)
    }

    /// Whether an airborne point at `flight_level` is near the field (a touchdown).
    fn near_field(&self, flight_level: f64) -> bool {
        match self.field_level {
            Some(f) => flight_level <= f + TOUCHDOWN_ABOVE_FIELD_FL,
            None => flight_level <= TOUCHDOWN_MAX_FL,
        }
    }

    /// The air state standing in for a ground row without a usable one: level at the
    /// field (or the last known level), at rest, ISA.
    fn ground_air(&self) -> (AirPoint, Rates) {
        let fl = self
            .anchor
            .map(|a| a.flight_level)
            .or(self.field_level)
            .unwrap_or(0.0)
            .clamp(-20.0, 650.0);
        let t = isa_temperature_k(fl);
        let a = AirPoint {
            flight_level: fl,
            temperature: AirTemperature::Isa,
            air_temperature_k: t,
            speed_of_sound_m_s: speed_of_sound_m_s(t),
            speed_m_s: 0.0,
            horizontal: false,
            tailwind_m_s: 0.0,
            wind_east_m_s: 0.0,
            wind_north_m_s: 0.0,
            heading_deg: None,
            vertical: Vertical::Derive,
            latitude_deg: None,
            ground_track: None,
            gravity_m_s2: G_ISA_M_S2,
        };
        let r = Rates {
            rate_of_climb_m_s: 0.0,
            true_airspeed_m_s: 0.0,
            true_airspeed_rate_m_s2: 0.0,
            tailwind_rate_m_s2: 0.0,
            roll_acceleration_m_s2: 0.0,
        };
        (a, r)
    }

    /// Phase, fuel flow and mass of one point; it becomes the new anchor unless bad
    /// or filtered. `tag`: its row's tag. `roll`: a ground point that is part of the
    /// take-off roll. `seq`: its place in the order; `ahead`: what the window prepared
    /// for it.
    fn commit(&mut self, d: &Derived<()>, tag: T, roll: bool, seq: u64, ahead: Option<&Ahead>) {
        // The air state and rates read where they are (no copy).
        let &Derived {
            tag: (),
            time_s,
            ref air,
            ref rates,
            after_gap,
            spike_unchecked,
            hint,
        } = d;
        let on_ground = self.last_phase == Some(Phase::Ground);
        let touchdown = self.anchor.is_some_and(|an| {
            an.phase != Phase::Ground
                && self.near_field(an.flight_level)
                && !is_climbing(an.rate_of_climb_m_s)
        });
        // The row's own air state and rates, read where they are (no copy), or those
        // standing in for them (`ground_air`).
        let ground;
        let (a, r, forced) = match (air, rates) {
            (Err(bad), _) if is_time_reason(bad) => {
                return self.bridged(tag, time_s, *bad, after_gap, None)
            }
            (_, _) if hint.on_ground_flag => {
                ground = self.ground_air();
                (&ground.0, &ground.1, Some(GroundReason::OnGroundFlag))
            }
            (Err(bad), _)
                if hint.no_altitude
                    && bad.reason == BadData::InvalidAltitude
                    && (on_ground || touchdown) =>
            {
                ground = self.ground_air();
                (&ground.0, &ground.1, Some(GroundReason::NoAltitude))
            }
            (Err(bad), _) => return self.bridged(tag, time_s, *bad, after_gap, None),
            // Rates are computed for every good point; keep the row if that ever fails.
            (Ok(_), None) => {
                let bad = BadPoint::new(BadData::ModelRejected, "rates", f64::NAN, "derived");
                return self.bridged(tag, time_s, bad, after_gap, None);
            }
            (Ok(a), Some(r)) => {
                let stale = on_ground
                    && r.true_airspeed_m_s >= GROUND_SPEED_LIMIT_M_S
                    && hint.speed == self.frozen_speed;
                (a, r, stale.then_some(GroundReason::StaleSpeed))
            }
        };
        if on_ground && hint.speed.is_finite() && hint.speed != self.frozen_speed {
            self.frozen_speed = f64::NAN;
        }
        let classify = |tracker: &mut PhaseTracker| {
            if forced.is_some() {
                tracker.classify(a.flight_level, 0.0, 0.0)
            } else if roll {
                tracker.classify(a.flight_level, r.true_airspeed_m_s, r.rate_of_climb_m_s);
                Phase::TakeOff
            } else {
                tracker.classify(a.flight_level, r.true_airspeed_m_s, r.rate_of_climb_m_s)
            }
        };
        let mut tracker = self.tracker;
        let mut phase = classify(&mut tracker);

        // Ground stops and flights.
        let interval = self.anchor.map(|an| time_s - an.time_s);
        let stop_interval = self
            .anchor
            .is_some_and(|an| an.near_ground() && time_s - an.time_s >= GROUND_STOP_S);
        let beyond_flight = interval.is_some_and(|dt| dt > MAX_FLIGHT_INTERVAL_S);
        let departs = phase != Phase::Ground;
        let new_flight = beyond_flight
            || (self.flight.airborne && departs && (self.flight.stopped || stop_interval));
        if new_flight {
            let start = if beyond_flight {
                FlightStart::LongInterval
            } else {
                FlightStart::GroundStop
            };
            self.flush_pending(None);
            self.close_flight();
            // After a ground stop with data up to the departure, the interval from the
            // last ground row to the departure belongs to the new flight, from its
            // initial mass (as for a record that starts with the taxi).
            let keep = (!beyond_flight && !stop_interval)
                .then_some(self.anchor)
                .flatten()
                .filter(|an| an.phase == Phase::Ground);
            self.start_flight(start, keep);
            tracker = PhaseTracker::default();
            phase = classify(&mut tracker);
        }
        let stop_interval = stop_interval && !new_flight;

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
        // The point's flight state, built where it is read (the chain's step reads
        // only its Mach number).
        let state = || point_state(a, r, self.initial_mass_kg);
        let opts = self.options.model;
        let eval = |m: f64| {
            evaluate(
                self.aircraft,
                &FlightState {
                    mass_kg: m,
                    ..state()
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
        // A clean point's state is checked once (by the window, or here at a first
        // mass); the point model then runs at each mass the integration needs
        // (`with_mass`).
        let ahead = ahead.filter(|_| forced.is_none());
        let ahead_end = ahead.and_then(|x| x.end.as_ref().map(|e| (e, x.gravity_m_s2)));
        debug_assert!(ahead_end.is_none_or(|((c, _), _)| same_but_mass(c.state(), &state())));
        let checked_at = |m: f64| match ahead_end {
            Some(((c, _), g)) => c.with_gravity(g).at_mass(self.aircraft, m),
            None => check_point(
                self.aircraft,
                &FlightState {
                    mass_kg: m,
                    ..state()
                },
                &opts,
            ),
        };

        // Mass here: from the anchor over the interval, or the initial mass.
        let start_mass = self.initial_mass_kg - added.0;
        let mut chained_end = None;
        let (mass, result, checked): (f64, Option<Evaluated>, Option<CheckedPoint>) =
            match (&self.anchor, kind) {
                (None, Kind::Clean) => match checked_at(start_mass.max(floor)) {
                    Ok(c) => {
                        let p = evaluate_checked(self.aircraft, &c, &opts);
                        (
                            start_mass,
                            Some(Evaluated::of(self.aircraft, &state(), &p)),
                            Some(c),
                        )
                    }
                    Err(e) => return self.rejected(tag, time_s, e, after_gap, *a, *r),
                },
                (None, _) => (start_mass, None, None),
                // A ground stop: parked, no fuel.
                (Some(an), _) if stop_interval => (an.mass_kg, None, None),
                (Some(an), Kind::Clean) => 'clean: {
                    let dt = time_s - an.time_s;
                    let m0 = an.mass_kg;
                    let guess = (m0 - an.fuel_flow_kg_s * dt).max(floor);
                    // `(dt / MAX_INTEGRATION_STEP_S).ceil().max(1.0) as u32`, without
                    // the call for the usual interval (one step).
                    let steps = match dt / MAX_INTEGRATION_STEP_S {
                        x if x > 1.0 => x.ceil() as u32,
                        _ => 1,
                    };
                    // The step the window's chain took when it started from this
                    // point's anchor (`predict_window`; to ~5e-13 of the mass): the
                    // end state needs only its masses checked (at the guess, as
                    // below, and at the final mass).
                    if let (
                        (Kind::Clean, Some(start)),
                        Some(((c, end_lane), g)),
                        Some(&Ahead {
                            mid: Some((from_seq, _)),
                            predicted: Some(p),
                            ..
                        }),
                    ) = ((an.kind, &self.anchor_checked), ahead_end, ahead)
                    {
                        if steps == 1
                            && an.seq + 1 == seq
                            && from_seq == an.seq
                            // (A constant state takes `rk4`'s own path.)
                            && (start.state().mass_kg != guess
                                || !same_but_mass(start.state(), c.state()))
                            && p.start_mass_kg.to_bits() == m0.to_bits()
                            && p.start_fuel_flow_kg_s.to_bits() == an.fuel_flow_kg_s.to_bits()
                        {
                            if let Err(e) = check_mass(self.aircraft, guess) {
                                return self.rejected(tag, time_s, e, after_gap, *a, *r);
                            }
                            let end_point = Evaluated::of_lane(
                                &self.chain.end_points,
                                *end_lane,
                                self.end_limits[*end_lane],
                            );
                            // Its checked end state is built once, for the anchor.
                            chained_end = Some((c, g));
                            break 'clean (p.final_mass_kg, Some(end_point), None);
                        }
                    }
                    let end = match checked_at(guess) {
                        Ok(c) => c,
                        Err(e) => return self.rejected(tag, time_s, e, after_gap, *a, *r),
                    };
                    // RK4 from the previous clean point, whose fuel flow at its own mass
                    // is the first stage: from the window's prepared midpoint and end
                    // when it has them for this interval (the same bits).
                    let rk4 = match (an.kind, &self.anchor_checked) {
                        (Kind::Clean, Some(start)) => {
                            match (ahead_end, ahead.and_then(|x| x.mid.as_ref())) {
                                (Some((&(_, end_lane), _)), Some(&(from_seq, mid_lane)))
                                    if steps == 1
                                        && an.seq + 1 == seq
                                        && from_seq == an.seq
                                        // (A constant state takes `rk4`'s own path.)
                                        && (start.state().mass_kg != end.state().mass_kg
                                            || start.state() != end.state()) =>
                                {
                                    integrate_prepared_interval(
                                        self.aircraft,
                                        &self.prepared,
                                        mid_lane,
                                        end_lane,
                                        dt,
                                        m0,
                                        an.fuel_flow_kg_s,
                                        &opts,
                                    )
                                    .ok()
                                    .map(|(m, p)| (m, Evaluated::of(self.aircraft, &state(), &p)))
                                }
                                _ => integrate_checked(
                                    self.aircraft,
                                    start,
                                    &end,
                                    dt,
                                    m0,
                                    Some(an.fuel_flow_kg_s),
                                    &opts,
                                    steps,
                                )
                                .ok()
                                .map(|step| {
                                    (
                                        step.final_mass_kg,
                                        Evaluated::of(self.aircraft, &state(), &step.end_point),
                                    )
                                }),
                            }
                        }
                        _ => None,
                    };
                    match rk4 {
                        Some((final_mass_kg, end_point)) => {
                            (final_mass_kg, Some(end_point), Some(end))
                        }
                        // Mixed interval (or RK4 refused an interior state): trapezoid.
                        None => {
                            let guess = evaluate_checked(self.aircraft, &end, &opts);
                            (
                                m0 - 0.5 * dt * (an.fuel_flow_kg_s + guess.fuel_flow_kg_s),
                                None,
                                Some(end),
                            )
                        }
                    }
                }
                (Some(an), k) => {
                    let dt = time_s - an.time_s;
                    let m = an.mass_kg - 0.5 * dt * (an.fuel_flow_kg_s + rate_of(k));
                    (m, None, None)
                }
            };
        // Below the floor: hold the mass there and count no more fuel.
        let at_floor = mass < floor;
        let mass = mass.max(floor);
        // The point model at the mass of the point (RK4 gives it, unless clamped).
        let (result, checked) = match (kind, result, checked) {
            (Kind::Clean, Some(p), c) if !at_floor => (Some(p), c),
            (Kind::Clean, _, c) => {
                let c = match c {
                    Some(c) => c.with_mass(self.aircraft, mass),
                    None => checked_at(mass),
                };
                match c {
                    Ok(c) => {
                        let p = evaluate_checked(self.aircraft, &c, &opts);
                        (Some(Evaluated::of(self.aircraft, &state(), &p)), Some(c))
                    }
                    Err(e) => return self.rejected(tag, time_s, e, after_gap, *a, *r),
                }
            }
            _ => (None, None),
        };
        // (A point checked at this mass already is that point.)
        let checked = checked.and_then(|c| {
            if c.state().mass_kg.to_bits() == mass.to_bits() {
                Some(c)
            } else {
                c.with_mass(self.aircraft, mass).ok()
            }
        });

        // Output of this point.
        let mut o = PointOutput::blank(time_s, Status::new(StatusKind::Ok));
        fill_air(&mut o, a, r);
        o.mach = state().mach;
        o.phase = phase;
        o.status.after_gap = after_gap;
        o.status.spike_unchecked = spike_unchecked;
        o.status.new_flight = new_flight;
        let fuel_flow = match (kind, &result) {
            (Kind::Clean, Some(p)) => {
                o.lift_coefficient = p.lift_coefficient;
                o.drag_coefficient = p.drag_coefficient;
                o.lift_to_drag = p.lift_to_drag;
                o.thrust_n = p.thrust_n;
                o.overall_efficiency_in_service = p.overall_efficiency_in_service;
                o.status.model_flags = p.flags;
                o.limits = p.limits;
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
                o.status.ground = forced;
                if forced.is_some() {
                    // No air state of its own: nothing to show but the fuel and mass.
                    for x in [
                        &mut o.flight_level,
                        &mut o.air_temperature_k,
                        &mut o.mach,
                        &mut o.true_airspeed_m_s,
                        &mut o.rate_of_climb_m_s,
                        &mut o.true_airspeed_rate_m_s2,
                        &mut o.tailwind_m_s,
                        &mut o.tailwind_rate_m_s2,
                    ] {
                        *x = f64::NAN;
                    }
                }
                rate_of(kind)
            }
        };
        o.fuel_flow_kg_s = fuel_flow;
        if self.options.filter_envelope && !o.limits.is_empty() {
            o.status.kind = StatusKind::Filtered;
            self.park(o, tag);
            return;
        }

        // Commit: this point becomes the anchor; bridged points between get their mass.
        self.tracker = tracker;
        self.departure_start_s = departure_start;
        if phase == Phase::Ground {
            if !on_ground {
                self.frozen_speed = hint.speed;
                if self.flight.airborne {
                    self.flight.ground_since_s = Some(time_s);
                }
            }
            if forced.is_none() || forced == Some(GroundReason::StaleSpeed) {
                self.field_level = Some(a.flight_level);
            }
            let parked = self
                .flight
                .ground_since_s
                .is_some_and(|g| time_s - g >= GROUND_STOP_S);
            if self.flight.airborne && (parked || stop_interval) {
                self.flight.stopped = true;
            }
        } else {
            if starts_departure && self.anchor.is_some_and(|an| an.phase == Phase::Ground) {
                // A lift-off (or the start of the roll) from the ground: the field.
                self.field_level = Some(a.flight_level);
            }
            self.flight.airborne = true;
            self.flight.ground_since_s = None;
        }
        self.last_phase = Some(phase);
        if added.1 > 0.0 {
            self.flight.totals.add(Phase::TakeOff, added.0, added.1);
            self.flight.lto_added_fuel_kg += added.0;
            self.flight.lto_added_time_s += added.1;
        }
        if at_floor {
            o.status.mass_floor = true;
            if self.summary.points_at_mass_floor == 0 && !self.floor_warned() {
                self.summary.warnings.push(format!(
                    "at t = {} s the mass would drop below {floor:.0} kg ({MASS_FLOOR_FRACTION} MTOM): \
                     it is held there and later fuel is not counted (initial mass too low, or a wrong record)",
                    MessageValue(time_s)
                ));
            }
        }
        let totals = &mut self.flight.totals;
        totals.phases[phase.index()].points += 1;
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
                let fuel = an.mass_kg - mass;
                if stop_interval {
                    totals.add(Phase::Ground, 0.0, dt);
                } else {
                    totals.add(an.phase, 0.5 * fuel, 0.5 * dt);
                    totals.add(phase, 0.5 * fuel, 0.5 * dt);
                    if let Some((e, l, f)) = an.cruise {
                        totals.add_cruise(0.5 * dt, e, l, f);
                    }
                    if let Some((e, l, f)) = cruise {
                        totals.add_cruise(0.5 * dt, e, l, f);
                    }
                    self.summary.longest_interval_s = self.summary.longest_interval_s.max(dt);
                    if dt > LONG_INTERVAL_S {
                        o.status.long_interval = true;
                    }
                }
                (an.time_s, an.mass_kg)
            }
            None => {
                totals.first_time_s = Some(time_s);
                (time_s, mass)
            }
        };
        totals.last_time_s = Some(time_s);
        // Rows without an altitude waiting at the start of a flight whose first point is
        // on the ground or taking off were surface rows.
        let surface_before = self.anchor.is_none()
            && (phase == Phase::Ground
                || (self.near_field(a.flight_level) && !is_descending(r.rate_of_climb_m_s)));
        if surface_before {
            self.pending_to_ground();
        }
        self.flush_pending(Some((t0, m0, time_s, mass)));
        o.mass_kg = mass;
        o.fuel_burned_kg = self.initial_mass_kg - mass;
        self.emit(o, tag);
        self.anchor = Some(Anchor {
            seq,
            time_s,
            mass_kg: mass,
            kind,
            fuel_flow_kg_s: fuel_flow,
            phase,
            flight_level: a.flight_level,
            rate_of_climb_m_s: r.rate_of_climb_m_s,
            cruise,
        });
        // (At the floor, the chain's end state was checked at the floor above, as
        // `checked_at` does.)
        self.anchor_checked = match chained_end {
            Some((c, g)) if !at_floor => c.with_gravity(g).at_mass(self.aircraft, mass).ok(),
            _ => checked,
        };
    }

    /// Whether the mass-floor warning has been given.
    fn floor_warned(&self) -> bool {
        self.summary
            .warnings
            .iter()
            .any(|w| w.contains("the mass would drop below"))
    }

    /// The waiting rows without an altitude (and a usable time) become ground rows.
    fn pending_to_ground(&mut self) {
        for (o, _) in self.pending.iter_mut() {
            let no_altitude =
                matches!(o.status.kind, StatusKind::Bridged(BadData::InvalidAltitude))
                    && o.status.detail.is_some_and(|d| d.value.is_nan());
            if no_altitude {
                let mut s = Status::new(StatusKind::Ground);
                s.ground = Some(GroundReason::NoAltitude);
                s.after_gap = o.status.after_gap;
                o.status = s;
                o.phase = Phase::Ground;
                o.fuel_flow_kg_s = 0.0;
            }
        }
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
            _ => Detail::allowed("model", f64::NAN, "a valid state"),
        };
        let bad = BadPoint {
            reason: BadData::ModelRejected,
            detail,
        };
        self.bridged(tag, time_s, bad, after_gap, Some((a, r)));
    }

    /// Gives the waiting points their mass: linear in time between the two good points
    /// around them (by the fraction of the interval, so no product of times can
    /// overflow); a point whose time is unusable (missing, repeated, out of order)
    /// takes the mass of the row before it, so the mass column never rises.
    #[inline(always)]
    fn flush_pending(&mut self, span: Option<(f64, f64, f64, f64)>) {
        if !self.pending.is_empty() {
            self.flush_pending_now(span);
        }
    }

    /// `flush_pending` of the points waiting (the rare case, out of line).
    #[inline(never)]
    fn flush_pending_now(&mut self, span: Option<(f64, f64, f64, f64)>) {
        let mut last = self.anchor.map_or(self.initial_mass_kg, |an| an.mass_kg);
        // Drained in place: the buffer keeps its capacity (no allocation per bridged run).
        let mut pending = std::mem::take(&mut self.pending);
        for (mut o, tag) in pending.drain(..) {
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
                    let fraction = (o.time_s - t0) / (t1 - t0);
                    (m0 + (m1 - m0) * fraction).min(last)
                }
                _ => last,
            };
            last = m;
            o.mass_kg = m;
            o.fuel_burned_kg = self.initial_mass_kg - m;
            self.emit(o, tag);
        }
        self.pending = pending;
    }

    /// Starts the next flight; `keep`: the last ground row, the start of its first
    /// interval (at the initial mass).
    fn start_flight(&mut self, start: FlightStart, keep: Option<Anchor>) {
        self.flight = Flight {
            number: self.flight.number + 1,
            start,
            ..Flight::default()
        };
        self.anchor = keep.map(|an| Anchor {
            mass_kg: self.initial_mass_kg,
            ..an
        });
        self.anchor_checked = None;
        self.flight.totals.first_time_s = keep.map(|an| an.time_s);
        self.tracker = PhaseTracker::default();
        self.departure_start_s = None;
        self.last_phase = keep.map(|an| an.phase);
        self.frozen_speed = f64::NAN;
    }

    /// Closes the flight under way: the LTO approach it lacks, its summary, the totals.
    fn close_flight(&mut self) {
        let mut final_mass = self.anchor.map_or(self.initial_mass_kg, |a| a.mass_kg);
        if self.options.lto {
            if let Some(an) = self.anchor {
                if an.phase != Phase::Ground && is_descending(an.rate_of_climb_m_s) {
                    // The flight ends airborne on the way down: the rest of the approach
                    // (Section 8).
                    let share = (an.flight_level / CLEAN_CONFIGURATION_MIN_FL).clamp(0.0, 1.0);
                    let t = APPROACH.time_s * share;
                    let fuel = (self.lto_fuel_flow(&APPROACH) * t)
                        .min(final_mass - self.mass_floor_kg)
                        .max(0.0);
                    self.flight.totals.add(Phase::Approach, fuel, t);
                    self.flight.lto_added_fuel_kg += fuel;
                    self.flight.lto_added_time_s += t;
                    final_mass -= fuel;
                }
            }
        }
        let f = &self.flight;
        let (start, end) = match (f.totals.first_time_s, f.totals.last_time_s) {
            (Some(a), Some(b)) => (a, b),
            _ => (f64::NAN, f64::NAN),
        };
        let duration = if start.is_finite() { end - start } else { 0.0 };
        let c = f.counts;
        let summary = FlightSummary {
            flight: f.number,
            start_reason: f.start,
            start_time_s: start,
            end_time_s: end,
            duration_s: duration,
            initial_mass_kg: self.initial_mass_kg,
            final_mass_kg: final_mass,
            trip_fuel_kg: self.initial_mass_kg - final_mass,
            points: c.points,
            points_bridged: c.bridged,
            points_filtered: c.filtered,
            points_computed: c.computed,
            points_lto: c.lto,
            points_ground: c.ground,
            lto_added_fuel_kg: f.lto_added_fuel_kg,
            lto_added_time_s: f.lto_added_time_s,
            phases: phase_map(&f.totals.phases),
            phase_totals: f.totals.phases,
        };
        if c.points > 0 && c.bridged as f64 > BRIDGED_SHARE_WARNING * c.points as f64 {
            self.summary.warnings.push(format!(
                "flight {}: {} of its {} rows ({:.0} %) were bridged (bad data): its fuel rests on \
                 interpolation (see bridged_by_reason and the status column)",
                f.number,
                c.bridged,
                c.points,
                100.0 * c.bridged as f64 / c.points as f64
            ));
        }
        self.all.merge(&f.totals);
        let s = &mut self.summary;
        s.trip_fuel_kg += summary.trip_fuel_kg;
        s.final_mass_kg = final_mass;
        s.duration_s += duration;
        s.lto_added_fuel_kg += summary.lto_added_fuel_kg;
        s.lto_added_time_s += summary.lto_added_time_s;
        s.flights.push(summary);
    }

    /// Processes what is held and closes the summary.
    pub fn finish(&mut self) {
        self.run_window();
        self.release_held(false);
        self.flush_pending(None);
        self.close_flight();
        let s = &mut self.summary;
        s.phases = self.all.phase_map();
        let (e, l, f) = self.all.cruise_means();
        s.cruise_mean_overall_efficiency_in_service = e;
        s.cruise_mean_lift_to_drag = l;
        s.cruise_mean_fuel_flow_kg_s = f;
        s.bridged_by_reason = reason_map(&self.bridged);
        s.ground_by_reason = ground_map(&self.ground);
        s.phase_totals = self.all.phases;
        s.bridged_counts = self.bridged;
        s.ground_counts = self.ground;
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
                "{} integration intervals are longer than {LONG_INTERVAL_S:.0} s (longest {} s): \
                 the state is interpolated linearly across them (status long_interval)",
                s.long_intervals,
                MessageValue(s.longest_interval_s.round())
            ));
        }
        if s.points_computed + s.points_lto == 0 && s.points > 0 {
            s.warnings
                .push("no airborne point could be computed".into());
        }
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
