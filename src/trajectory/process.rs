//! The streaming pipeline: checks and air state per point, spike filter, smoothed
//! derivatives, phase, point model, envelope check and mass integration.
//!
//! Each stage looks at most half a smoothing window ahead, so the processor holds about
//! one window of points (plus any run of bridged points waiting for the next good one),
//! whatever the length of the record; results come out in input order.

use super::air::{air_point, AirPoint};
use super::input::{Sample, Vertical};
use super::phases::{Phase, PhaseTracker};
use super::smoothing::{median, window_weight, LineFit};
use super::status::{lto_token, BadData, Status, StatusKind};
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
/// Spike thresholds: distance from the running median of the neighbours.
pub const SPIKE_FLIGHT_LEVEL: f64 = 3.0;
pub const SPIKE_SPEED_M_S: f64 = 15.0;
/// Fewest neighbours in the window for the spike test to be made.
const SPIKE_MIN_NEIGHBOURS: usize = 4;
/// Longest RK4 step in the mass integration; longer intervals are split, s.
pub const MAX_INTEGRATION_STEP_S: f64 = 60.0;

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
}

struct Entry<T> {
    tag: Option<T>,
    /// Own time if accepted, else the last accepted time before it (for windowing).
    t_order: f64,
    time_s: f64,
    air: Result<AirPoint, BadData>,
    after_gap: bool,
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
    /// (η_o, L/D, ṁ) of a computed cruise point, for the cruise means.
    cruise: Option<(f64, f64, f64)>,
}

/// Processes a trajectory point by point. Push samples in order, take results with
/// `next_output`, call `finish` after the last sample, then read `summary`.
pub struct FlightProcessor<'a, T> {
    aircraft: &'a Aircraft,
    options: TrajectoryOptions,
    initial_mass_kg: f64,
    half_s: f64,
    queue: VecDeque<Entry<T>>,
    base: u64,
    next_spike: u64,
    next_derive: u64,
    last_time_s: Option<f64>,
    /// The last good point dropped from the window (for the secant fallback).
    dropped_good: Option<(f64, AirPoint)>,
    scratch: Vec<f64>,
    // Integration stage.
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
        if !(initial_mass_kg.is_finite() && initial_mass_kg > 0.0 && initial_mass_kg <= 2.0e6) {
            return Err(ModelError::InvalidInput {
                field: "initial_mass_kg",
                value: initial_mass_kg,
                allowed: "0 < initial_mass_kg <= 2e6",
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
        if initial_mass_kg > aircraft.mtom_kg * 1.001 {
            summary.warnings.push(format!(
                "initial mass {initial_mass_kg:.0} kg is above the MTOM of {:.0} kg (Eq. 49)",
                aircraft.mtom_kg
            ));
        }
        Ok(FlightProcessor {
            aircraft,
            options,
            initial_mass_kg,
            half_s: 0.5 * w,
            queue: VecDeque::new(),
            base: 0,
            next_spike: 0,
            next_derive: 0,
            last_time_s: None,
            dropped_good: None,
            scratch: Vec::new(),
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
        let mut after_gap = false;
        let time_check = if !t.is_finite() {
            Err(BadData::InvalidTime)
        } else {
            match self.last_time_s {
                Some(last) if t == last => Err(BadData::DuplicateTime),
                Some(last) if t < last => Err(BadData::TimeNotMonotonic),
                Some(last) => {
                    after_gap = t - last > self.options.smoothing_window_s.max(1.0);
                    Ok(())
                }
                None => Ok(()),
            }
        };
        let t_order = match time_check {
            Ok(()) => {
                self.last_time_s = Some(t);
                t
            }
            Err(_) => self.last_time_s.unwrap_or(f64::NEG_INFINITY),
        };
        let air = time_check.and_then(|()| air_point(&sample, self.options.model.constant_gravity));
        self.queue.push_back(Entry {
            tag: Some(tag),
            t_order,
            time_s: t,
            air,
            after_gap,
        });
        self.advance(false);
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
        self.close();
        self.finished = true;
    }

    /// Points held inside (window, bridged run, ready results): bounded by the window
    /// and the longest run of bad points, not by the record's length.
    pub fn buffered_points(&self) -> usize {
        self.queue.len() + self.pending.len() + self.out.len()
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

    fn advance(&mut self, finishing: bool) {
        let latest = self.last_time_s.unwrap_or(f64::NEG_INFINITY);
        // Spike test: needs half a window ahead.
        while self.next_spike < self.end() {
            let i = self.next_spike;
            let ready = match &self.entry(i).air {
                Err(_) => true,
                Ok(_) => finishing || latest > self.entry(i).t_order + self.half_s,
            };
            if !ready {
                break;
            }
            self.spike_test(i);
            self.next_spike += 1;
        }
        // Derivatives: every point within half a window ahead must be spike-tested.
        while self.next_derive < self.next_spike {
            let i = self.next_derive;
            let e = self.entry(i);
            let ready = match &e.air {
                Err(_) => true,
                Ok(_) => {
                    finishing
                        || (self.next_spike < self.end()
                            && self.entry(self.next_spike).t_order > e.t_order + self.half_s)
                }
            };
            if !ready {
                break;
            }
            let rates = match &self.entry(i).air {
                Ok(a) => Some(self.rates(i, *a)),
                Err(_) => None,
            };
            let idx = (i - self.base) as usize;
            self.next_derive += 1;
            // Each entry is passed on exactly once (the index only moves forward).
            let Some(tag) = self.queue[idx].tag.take() else {
                continue;
            };
            let (time_s, air, after_gap) = {
                let e = &self.queue[idx];
                (e.time_s, e.air, e.after_gap)
            };
            self.integrate(tag, time_s, air, rates, after_gap);
        }
        // Drop what no later window can reach.
        let t_ref = if self.next_derive < self.end() {
            self.entry(self.next_derive).t_order
        } else {
            latest
        };
        while self.base < self.next_derive {
            let front = &self.queue[0];
            if front.t_order >= t_ref - self.half_s && front.air.is_ok() {
                break;
            }
            let Some(e) = self.queue.pop_front() else {
                break;
            };
            if let Ok(a) = e.air {
                self.dropped_good = Some((e.t_order, a));
            }
            self.base += 1;
        }
    }

    fn spike_test(&mut self, i: u64) {
        let (t, a) = match &self.entry(i).air {
            Ok(a) => (self.entry(i).t_order, *a),
            Err(_) => return,
        };
        let half = self.half_s;
        let neighbours =
            |q: &VecDeque<Entry<T>>, f: &dyn Fn(&AirPoint) -> f64, out: &mut Vec<f64>| {
                out.clear();
                for e in q.iter() {
                    // The point itself is left out (good points have distinct times).
                    if let Ok(b) = &e.air {
                        if (e.t_order - t).abs() <= half && e.t_order != t {
                            out.push(f(b));
                        }
                    }
                }
            };
        let mut scratch = std::mem::take(&mut self.scratch);
        neighbours(&self.queue, &|b| b.flight_level, &mut scratch);
        let mut verdict = None;
        if scratch.len() >= SPIKE_MIN_NEIGHBOURS {
            let m = median(&mut scratch).unwrap_or(a.flight_level);
            if (a.flight_level - m).abs() > SPIKE_FLIGHT_LEVEL {
                verdict = Some(BadData::SpikeAltitude);
            }
            if verdict.is_none() {
                neighbours(&self.queue, &|b| b.speed_m_s, &mut scratch);
                let m = median(&mut scratch).unwrap_or(a.speed_m_s);
                if (a.speed_m_s - m).abs() > SPIKE_SPEED_M_S {
                    verdict = Some(BadData::SpikeSpeed);
                }
            }
        }
        self.scratch = scratch;
        if let Some(v) = verdict {
            let idx = (i - self.base) as usize;
            self.queue[idx].air = Err(v);
        }
    }

    /// Smoothed slopes of flight level, airspeed and tail wind at entry `i`.
    fn rates(&self, i: u64, a: AirPoint) -> Rates {
        let t = self.entry(i).t_order;
        let half = self.half_s;
        let (mut fl, mut v) = (LineFit::default(), LineFit::default());
        let (mut we, mut wn) = (LineFit::default(), LineFit::default());
        let mut prev: Option<(f64, AirPoint)> = self.dropped_good;
        let mut next: Option<(f64, AirPoint)> = None;
        for (k, e) in self.queue.iter().enumerate() {
            let Ok(b) = &e.air else { continue };
            let dt = e.t_order - t;
            let w = window_weight(dt, half);
            if w > 0.0 {
                fl.add(dt, b.flight_level, w);
                v.add(dt, b.speed_m_s, w);
                we.add(dt, b.wind_east_m_s, w);
                wn.add(dt, b.wind_north_m_s, w);
            }
            let index = self.base + k as u64;
            if index < i {
                prev = Some((e.t_order, *b));
            } else if index > i && next.is_none() {
                next = Some((e.t_order, *b));
            }
        }
        // Fewer than two points in the window: the secant through the nearest neighbours.
        let secant = |f: &dyn Fn(&AirPoint) -> f64| -> f64 {
            match (prev, next) {
                (Some((t0, p)), Some((t1, n))) => (f(&n) - f(&p)) / (t1 - t0),
                (Some((t0, p)), None) => (f(&a) - f(&p)) / (t - t0),
                (None, Some((t1, n))) => (f(&n) - f(&a)) / (t1 - t),
                (None, None) => 0.0,
            }
        };
        let fl_rate = fl.slope().unwrap_or_else(|| secant(&|b| b.flight_level));
        let v_rate = v.slope().unwrap_or_else(|| secant(&|b| b.speed_m_s));
        // Eq. (13)'s dV_w/dt is the inertial force of a changing wind: the rate of change
        // of the wind *vector* along the heading. Differentiating V_tw of Eq. (12) itself
        // would add a spurious V_w·dβ_h/dt in every turn (1.4 m/s², a third of the cruise
        // thrust, in a rate-one turn with 43 m/s of wind), though a uniform wind exerts
        // no force on a turning aircraft.
        let tw_rate = match a.heading_deg {
            Some(h) => {
                let de = we.slope().unwrap_or_else(|| secant(&|b| b.wind_east_m_s));
                let dn = wn.slope().unwrap_or_else(|| secant(&|b| b.wind_north_m_s));
                de * h.to_radians().sin() + dn * h.to_radians().cos()
            }
            None => 0.0,
        };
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
        Rates {
            rate_of_climb_m_s: roc,
            true_airspeed_m_s: tas,
            true_airspeed_rate_m_s2: v_rate,
            tailwind_rate_m_s2: tw_rate,
        }
    }

    fn bridged(
        &mut self,
        tag: T,
        time_s: f64,
        reason: BadData,
        field: Option<&'static str>,
        after_gap: bool,
        air: Option<(AirPoint, Rates)>,
    ) {
        let mut status = Status::new(StatusKind::Bridged(reason));
        status.rejected_field = field;
        status.after_gap = after_gap;
        let mut o = PointOutput::blank(time_s, status);
        if let Some((a, r)) = air {
            fill_air(&mut o, &a, &r);
        }
        *self.totals.bridged.entry(reason.name()).or_insert(0) += 1;
        self.summary.points_bridged += 1;
        self.pending.push((o, tag));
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

    fn integrate(
        &mut self,
        tag: T,
        time_s: f64,
        air: Result<AirPoint, BadData>,
        rates: Option<Rates>,
        after_gap: bool,
    ) {
        let (a, r) = match (air, rates) {
            (Ok(a), Some(r)) => (a, r),
            (Err(reason), _) => return self.bridged(tag, time_s, reason, None, after_gap, None),
            // Rates are computed for every good point; keep the row if that ever fails.
            (Ok(_), None) => {
                return self.bridged(tag, time_s, BadData::ModelRejected, None, after_gap, None)
            }
        };
        let mut tracker = self.tracker;
        let phase = tracker.classify(a.flight_level, r.true_airspeed_m_s, r.rate_of_climb_m_s);
        let starts_departure =
            phase != Phase::Ground && matches!(self.last_phase, None | Some(Phase::Ground));
        let mut departure_start = self.departure_start_s;
        let mut added = (0.0, 0.0);
        if starts_departure {
            departure_start = Some(time_s);
            if self.anchor.is_none() && self.options.lto {
                added = self.missing_departure(a.flight_level);
                departure_start = Some(time_s - added.1);
            }
        }
        let kind = if phase == Phase::Ground {
            Kind::Ground
        } else if self.options.lto && phase.is_lto() {
            let mode = if phase == Phase::Approach {
                APPROACH
            } else if time_s - departure_start.unwrap_or(time_s) < TAKE_OFF.time_s {
                TAKE_OFF
            } else {
                CLIMB_OUT
            };
            Kind::Lto(mode)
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

        // Mass here: from the anchor over the interval, or the initial mass.
        let start_mass = self.initial_mass_kg - added.0;
        let (mass, result): (f64, Option<PointResult>) = match (&self.anchor, kind) {
            (None, Kind::Clean) => match eval(start_mass) {
                Ok(p) => (start_mass, Some(p)),
                Err(e) => return self.rejected(tag, time_s, e, after_gap, a, r),
            },
            (None, _) => (start_mass, None),
            (Some(an), Kind::Clean) => {
                let dt = time_s - an.time_s;
                let m0 = an.state.mass_kg;
                let guess = match eval(m0 - an.fuel_flow_kg_s * dt) {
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
                    None => {
                        // Mixed interval (or RK4 refused an interior state): trapezoid.
                        let m = m0 - 0.5 * dt * (an.fuel_flow_kg_s + guess.fuel_flow_kg_s);
                        match eval(m) {
                            Ok(p) => (m, Some(p)),
                            Err(e) => return self.rejected(tag, time_s, e, after_gap, a, r),
                        }
                    }
                }
            }
            (Some(an), k) => {
                let dt = time_s - an.time_s;
                let m = an.state.mass_kg - 0.5 * dt * (an.fuel_flow_kg_s + rate_of(k));
                (m, None)
            }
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
        let fuel_flow = match (kind, &result) {
            (Kind::Clean, Some(p)) => {
                o.lift_coefficient = p.lift_coefficient;
                o.drag_coefficient = p.drag_coefficient;
                o.lift_to_drag = p.lift_to_drag;
                o.thrust_n = p.thrust_n;
                o.overall_efficiency = p.overall_efficiency_in_service;
                o.status.model_flags = p.flags;
                o.point = Some(*p);
                o.limits = check_state(self.aircraft, &state, p, &opts, true);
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
        if !o.limits.is_empty() {
            self.summary.points_outside_envelope += 1;
        }
        if self.options.filter_envelope && !o.limits.is_empty() {
            o.status.kind = StatusKind::Filtered;
            self.summary.points_filtered += 1;
            self.pending.push((o, tag));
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
        let field = match e {
            ModelError::InvalidInput { field, .. } => Some(field),
            _ => None,
        };
        self.bridged(
            tag,
            time_s,
            BadData::ModelRejected,
            field,
            after_gap,
            Some((a, r)),
        );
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
                if an.phase != Phase::Ground {
                    // The record ends airborne: the rest of the approach (Section 8).
                    let share = (an.flight_level / CLEAN_CONFIGURATION_MIN_FL).clamp(0.0, 1.0);
                    let t = APPROACH.time_s * share;
                    let fuel = self.lto_fuel_flow(&APPROACH) * t;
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
