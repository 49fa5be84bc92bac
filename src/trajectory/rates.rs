//! The rates each point lacks, from its neighbours: the rate of climb from the smoothed
//! flight-level slope (Eq. 15), dV/dt and the wind rate of Eq. (13), and the short-window
//! acceleration that finds the take-off roll.
//!
//! Each slope is the least-squares line over the points within ±w/2 of the point
//! (`smoothing`), kept as running sums over a sliding window (`SlidingLine`): a point
//! enters the sums once when the window reaches it and leaves once, so the cost per
//! point does not grow with the window (the sums were recomputed over the whole window
//! for every point before: 18.8 s for the sample flight with `--smoothing-s 3600`).

use super::air::AirPoint;
use super::input::Vertical;
use super::phases::GROUND_SPEED_LIMIT_M_S;
use super::process::{Entry, Queue, Window, MAX_PENDING_POINTS};
use crate::atmosphere::isa_temperature_k;
use crate::kinematics::rate_of_climb_from_flight_level_rate;

/// Half-width of the window for the roll's acceleration (at most the smoothing
/// window's), s.
pub const ROLL_HALF_WINDOW_S: f64 = 5.0;

/// Derived rates of one point.
#[derive(Debug, Clone, Copy)]
pub(super) struct Rates {
    pub rate_of_climb_m_s: f64,
    pub true_airspeed_m_s: f64,
    pub true_airspeed_rate_m_s2: f64,
    pub tailwind_rate_m_s2: f64,
    /// dV/dt over at most ±`ROLL_HALF_WINDOW_S`, for the take-off roll test: a wide
    /// smoothing window would spread the roll's acceleration over the taxi around it.
    /// NaN at a true airspeed of `GROUND_SPEED_LIMIT_M_S` or more (not a roll; the
    /// window is slid only where it is read).
    pub roll_acceleration_m_s2: f64,
}

/// The least-squares line through `K` series sampled at the same times, over a window
/// of ±`half_s` that slides forward: sums about a moving origin, updated as points
/// enter and leave, and recomputed from the points kept when the centre has moved more
/// than a half window from the origin (so the sums stay small and rounding does not
/// accumulate; amortised O(1) per point).
#[derive(Debug)]
pub(super) struct SlidingLine<const K: usize> {
    half_s: f64,
    items: Queue<(f64, [f64; K])>,
    origin_t: f64,
    origin_x: [f64; K],
    s0: f64,
    s1: f64,
    s2: f64,
    sx: [f64; K],
    stx: [f64; K],
    /// The next window index to offer (each point is offered once).
    next_index: u64,
}

impl<const K: usize> SlidingLine<K> {
    pub fn new(half_s: f64) -> Self {
        SlidingLine {
            half_s,
            items: Queue::new(),
            origin_t: f64::NAN,
            origin_x: [0.0; K],
            s0: 0.0,
            s1: 0.0,
            s2: 0.0,
            sx: [0.0; K],
            stx: [0.0; K],
            next_index: 0,
        }
    }

    fn add(&mut self, t: f64, x: [f64; K], sign: f64) {
        let u = t - self.origin_t;
        self.s0 += sign;
        self.s1 += sign * u;
        self.s2 += sign * u * u;
        for (k, xk) in x.iter().enumerate() {
            let y = xk - self.origin_x[k];
            self.sx[k] += sign * y;
            self.stx[k] += sign * u * y;
        }
    }

    #[cold]
    #[inline(never)]
    fn rebase(&mut self, c: f64) {
        self.origin_t = c;
        self.origin_x = self.items.front().map_or([0.0; K], |p| p.1);
        (self.s0, self.s1, self.s2) = (0.0, 0.0, 0.0);
        self.sx = [0.0; K];
        self.stx = [0.0; K];
        for k in 0..self.items.len() {
            let (t, x) = self.items[k];
            self.add(t, x, 1.0);
        }
    }

    /// Moves the window to centre `c` (never backwards): offers the window's points
    /// from the last one offered up to `limit` (exclusive) while they are within
    /// `c + half_s`, taking those `pick` gives values for, and lets go of those before
    /// `c − half_s`.
    pub fn slide<T>(
        &mut self,
        c: f64,
        w: &Window<T>,
        limit: u64,
        pick: impl Fn(&Entry<T>) -> Option<[f64; K]>,
    ) {
        self.slide_unless(c, w, limit, pick, |_| false);
    }

    /// `slide`, stopped at the first point to offer that `stop` refuses: then that
    /// point and those after it are not offered yet, none has been let go of, and
    /// `false` comes back (a `slide` to the same centre finishes the move, the same
    /// operations in the same order).
    fn slide_unless<T>(
        &mut self,
        c: f64,
        w: &Window<T>,
        limit: u64,
        pick: impl Fn(&Entry<T>) -> Option<[f64; K]>,
        stop: impl Fn(&Entry<T>) -> bool,
    ) -> bool {
        if !(self.origin_t.is_finite() && (c - self.origin_t).abs() <= self.half_s.max(1.0)) {
            while self.items.front().is_some_and(|p| c - p.0 > self.half_s) {
                self.items.pop_front();
            }
            self.rebase(c);
        }
        let mut j = self.next_index.max(w.base);
        for e in w.entries(j, limit) {
            if e.t_order - c > self.half_s {
                break;
            }
            if stop(e) {
                self.next_index = j;
                return false;
            }
            if let Some(x) = pick(e) {
                self.items.push_back((e.t_order, x));
                self.add(e.t_order, x, 1.0);
            }
            j += 1;
        }
        self.next_index = j;
        while let Some(&(t, x)) = self.items.front() {
            if c - t <= self.half_s {
                break;
            }
            self.items.pop_front();
            self.add(t, x, -1.0);
        }
        true
    }

    /// The line of the series `series` alone (the same sums, so the same slopes and
    /// the same steps from here on).
    #[cold]
    #[inline(never)]
    fn part<const M: usize>(&self, series: [usize; M]) -> SlidingLine<M> {
        let mut items = Queue::new();
        for &(t, x) in self.items.iter() {
            items.push_back((t, series.map(|k| x[k])));
        }
        SlidingLine {
            half_s: self.half_s,
            items,
            origin_t: self.origin_t,
            origin_x: series.map(|k| self.origin_x[k]),
            s0: self.s0,
            s1: self.s1,
            s2: self.s2,
            sx: series.map(|k| self.sx[k]),
            stx: series.map(|k| self.stx[k]),
            next_index: self.next_index,
        }
    }

    /// Slope of series `k` at centre `c`, or `None` with fewer than two distinct times
    /// (as `LineFit::slope`).
    pub fn slope(&self, c: f64, k: usize) -> Option<f64> {
        self.slopes(c)[k]
    }

    /// `slope` of every series, the sums of the times moved to `c` once.
    #[inline]
    pub fn slopes(&self, c: f64) -> [Option<f64>; K] {
        let d = c - self.origin_t;
        let n = self.s0;
        let s1 = self.s1 - n * d;
        let s2 = self.s2 - 2.0 * d * self.s1 + n * d * d;
        let det = n * s2 - s1 * s1;
        let fit = n > 0.0 && det > 1e-12 * n * s2.max(1e-300);
        std::array::from_fn(|k| {
            let stx = self.stx[k] - d * self.sx[k];
            fit.then(|| (n * stx - s1 * self.sx[k]) / det)
        })
    }
}

/// What the secant fallback reads of a usable neighbour (also kept for the last usable
/// point dropped from the window).
#[derive(Debug, Clone, Copy)]
pub(super) struct Neighbour {
    pub t_order: f64,
    pub flight_level: f64,
    pub wind_east_m_s: f64,
    pub wind_north_m_s: f64,
    pub true_airspeed_m_s: f64,
}

impl Neighbour {
    pub fn of<T>(e: &Entry<T>, a: &AirPoint) -> Self {
        Neighbour {
            t_order: e.t_order,
            flight_level: a.flight_level,
            wind_east_m_s: a.wind_east_m_s,
            wind_north_m_s: a.wind_north_m_s,
            true_airspeed_m_s: e.true_airspeed_m_s,
        }
    }
}

/// The rate stages' sliding windows.
pub(super) struct RateStage {
    half_s: f64,
    flight_level: SlidingLine<1>,
    /// True airspeed, wind east, wind north.
    speed: SlidingLine<3>,
    /// `flight_level` and `speed` in one (flight level, true airspeed, wind east,
    /// wind north) while they hold the same points (`shared`): while every usable
    /// point has its true airspeed from the start (none horizontal), the speed line at
    /// a point's rates holds the points the flight-level line held at its rate of
    /// climb, so one line slid at the rate of climb gives both.
    both: SlidingLine<4>,
    /// `both` is in use: no usable point with a horizontal speed (or without a true
    /// airspeed) has been offered to it. At the first one it is split into
    /// `flight_level` and `speed` (`SlidingLine::part`), which go on from there.
    shared: bool,
    /// The slopes of true airspeed and wind that `both` gave at the rate of climb of
    /// the points (window indices) still waiting for their rates.
    speed_slopes: Queue<(u64, [Option<f64>; 3])>,
    roll: SlidingLine<1>,
    pub dropped_good: Option<Neighbour>,
    heading: LastSinCos,
}

/// sin and cos of the latest angle (degrees), kept: a record's heading repeats from one
/// point to the next along every straight leg, and the same bits give the same values.
#[derive(Debug, Clone, Copy)]
struct LastSinCos {
    deg_bits: u64,
    sin: f64,
    cos: f64,
}

impl LastSinCos {
    fn new() -> Self {
        // NaN bits no angle given here has (headings are finite).
        LastSinCos {
            deg_bits: f64::NAN.to_bits(),
            sin: f64::NAN,
            cos: f64::NAN,
        }
    }

    /// `deg.to_radians().sin()` and `.cos()`.
    #[inline]
    fn sin_cos(&mut self, deg: f64) -> (f64, f64) {
        if deg.to_bits() != self.deg_bits {
            let r = deg.to_radians();
            (self.sin, self.cos) = (r.sin(), r.cos());
            self.deg_bits = deg.to_bits();
        }
        (self.sin, self.cos)
    }
}

impl RateStage {
    pub fn new(smoothing_window_s: f64) -> Self {
        let half_s = 0.5 * smoothing_window_s;
        RateStage {
            half_s,
            flight_level: SlidingLine::new(half_s),
            speed: SlidingLine::new(half_s),
            both: SlidingLine::new(half_s),
            shared: true,
            speed_slopes: Queue::new(),
            roll: SlidingLine::new(half_s.min(ROLL_HALF_WINDOW_S)),
            dropped_good: None,
            heading: LastSinCos::new(),
        }
    }

    /// The flight-level and speed lines slid apart from the start, as if a point
    /// with a horizontal speed had come first (for the test that sharing them changes
    /// no bit).
    #[cfg(test)]
    pub fn unshared(&mut self) {
        self.shared = false;
    }

    /// Rate of climb at entry `i` (given, or from the smoothed flight-level slope by
    /// Eq. 15) and its true airspeed (√(V_h² + (dh/dt)²) from a horizontal speed).
    /// Every point within the window ahead has passed the spike test.
    pub fn vertical<T>(&mut self, w: &Window<T>, i: u64, a: &AirPoint) -> (f64, f64) {
        let t = w.entry(i).t_order;
        let own_speed = |e: &Entry<T>| {
            e.usable()
                .is_some_and(|b| b.horizontal || !e.true_airspeed_m_s.is_finite())
        };
        let both = |e: &Entry<T>| {
            e.usable().map(|b| {
                let v = e.true_airspeed_m_s;
                [b.flight_level, v, b.wind_east_m_s, b.wind_north_m_s]
            })
        };
        let fl_slope = if self.shared && self.both.slide_unless(t, w, w.next_spike, both, own_speed)
        {
            let [fl, v, east, north] = self.both.slopes(t);
            self.speed_slopes.push_back((i, [v, east, north]));
            fl
        } else {
            if self.shared {
                self.shared = false;
                self.flight_level = self.both.part([0]);
                self.speed = self.both.part([1, 2, 3]);
            }
            self.flight_level
                .slide(t, w, w.next_spike, |e| e.usable().map(|b| [b.flight_level]));
            self.flight_level.slope(t, 0)
        };
        let fl_rate = fl_slope.unwrap_or_else(|| {
            let (prev, next) = self.neighbours(w, i, w.next_spike, |_| true);
            secant(t, a.flight_level, prev, next, |n| n.flight_level)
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

    /// Smoothed slopes of true airspeed and tail wind at entry `i`. Every point within
    /// the window ahead has its true airspeed.
    pub fn rates<T>(&mut self, w: &Window<T>, i: u64, a: &AirPoint) -> Rates {
        let e = w.entry(i);
        let t = e.t_order;
        let limit = if a.horizontal {
            w.next_vertical
        } else {
            w.next_spike
        };
        fn with_tas<T>(e: &Entry<T>) -> Option<&AirPoint> {
            e.usable().filter(|_| e.true_airspeed_m_s.is_finite())
        }
        // Taken at the rate of climb while the lines are shared (each point that got a
        // rate of climb gets its rates, in the same order).
        let taken = match self.speed_slopes.front() {
            Some(&(j, slopes)) if j == i => {
                self.speed_slopes.pop_front();
                Some(slopes)
            }
            _ => None,
        };
        debug_assert!(taken.is_some() || !self.shared);
        let speed_slopes = taken.unwrap_or_else(|| {
            self.speed.slide(t, w, limit, |e| {
                with_tas(e).map(|b| [e.true_airspeed_m_s, b.wind_east_m_s, b.wind_north_m_s])
            });
            self.speed.slopes(t)
        });
        // The roll's window only where a take-off roll is looked for.
        let roll = e.true_airspeed_m_s < GROUND_SPEED_LIMIT_M_S;
        if roll {
            self.roll
                .slide(t, w, limit, |e| with_tas(e).map(|_| [e.true_airspeed_m_s]));
        }
        // The neighbours for the secant fallback, looked up only if a window is too short.
        let neighbours =
            || self.neighbours(w, i, w.next_vertical, |e| e.true_airspeed_m_s.is_finite());
        let secant_of = |x: f64, f: fn(Neighbour) -> f64| {
            let (prev, next) = neighbours();
            secant(t, x, prev, next, f)
        };
        let tas = e.true_airspeed_m_s;
        let v_secant = || secant_of(tas, |n| n.true_airspeed_m_s);
        let [v_slope, east_slope, north_slope] = speed_slopes;
        let v_rate = v_slope.unwrap_or_else(v_secant);
        let roll_acceleration_m_s2 = if roll {
            self.roll.slope(t, 0).unwrap_or_else(v_secant)
        } else {
            f64::NAN
        };
        // Eq. (13)'s dV_w/dt is the inertial force of a changing wind: the rate of change
        // of the wind *vector* along the heading. Differentiating V_tw of Eq. (12) itself
        // would add a spurious V_w·dβ_h/dt in every turn (1.4 m/s², a third of the cruise
        // thrust, in a rate-one turn with 43 m/s of wind), though a uniform wind exerts
        // no force on a turning aircraft.
        let tw_rate = match a.heading_deg {
            Some(h) => {
                let de =
                    east_slope.unwrap_or_else(|| secant_of(a.wind_east_m_s, |n| n.wind_east_m_s));
                let dn = north_slope
                    .unwrap_or_else(|| secant_of(a.wind_north_m_s, |n| n.wind_north_m_s));
                let (sin_h, cos_h) = self.heading.sin_cos(h);
                de * sin_h + dn * cos_h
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

    /// Whether entry `i`'s derivative can be taken now as far as the secant fallback
    /// goes: its window (±`half_s`) holds another usable point with a value for `ok` (a
    /// fit, no secant), or the first usable point after it with one is before `limit`
    /// (through the stage it needs, its spike verdict final), or more than
    /// `MAX_PENDING_POINTS` points wait after it (bounded memory: the secant is then
    /// one-sided).
    pub fn secant_ready<T>(
        &self,
        w: &Window<T>,
        i: u64,
        limit: u64,
        ok: impl Fn(&Entry<T>) -> bool,
    ) -> bool {
        let idx = (i - w.base) as usize;
        let t = w.queue[idx].t_order;
        let half = self.half_s;
        let usable = |e: &&Entry<T>| e.usable().is_some() && ok(e);
        let in_window = |e: &&Entry<T>| (e.t_order - t).abs() <= half && e.t_order != t;
        let before = w.queue[..idx].iter().rev();
        let fit = before
            .take_while(|e| e.t_order >= t - half)
            .filter(usable)
            .any(|e| in_window(&e));
        let lim = ((limit.max(i + 1) - w.base) as usize).min(w.queue.len());
        fit || w.queue[idx + 1..lim].iter().any(|e| usable(&e))
            || limit.saturating_sub(i) > MAX_PENDING_POINTS as u64
    }

    /// The nearest usable neighbours of entry `i` with a value for `ok`, before it and
    /// after it (before `limit`: through the stage it needs), for the secant fallback.
    #[cold]
    #[inline(never)]
    fn neighbours<T>(
        &self,
        w: &Window<T>,
        i: u64,
        limit: u64,
        ok: impl Fn(&Entry<T>) -> bool,
    ) -> (Option<Neighbour>, Option<Neighbour>) {
        let idx = (i - w.base) as usize;
        let pick = |e: &Entry<T>| e.usable().filter(|_| ok(e)).map(|a| Neighbour::of(e, a));
        let prev = w.queue[..idx]
            .iter()
            .rev()
            .find_map(pick)
            .or(self.dropped_good);
        let lim = ((limit.max(i + 1) - w.base) as usize).min(w.queue.len());
        let next = w.queue[idx + 1..lim].iter().find_map(pick);
        (prev, next)
    }
}

/// Slope through the nearest neighbours when the window holds fewer than two points.
fn secant(
    t: f64,
    x: f64,
    prev: Option<Neighbour>,
    next: Option<Neighbour>,
    f: impl Fn(Neighbour) -> f64,
) -> f64 {
    match (prev, next) {
        (Some(p), Some(n)) => (f(n) - f(p)) / (n.t_order - p.t_order),
        (Some(p), None) => (x - f(p)) / (t - p.t_order),
        (None, Some(n)) => (f(n) - x) / (n.t_order - t),
        (None, None) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;
    use crate::trajectory::input::Speed;
    use crate::trajectory::process::{run_all, FlightProcessor, TrajectoryOptions};
    use crate::trajectory::smoothing::LineFit;
    use crate::trajectory::status::StatusKind;
    use crate::trajectory::synthetic::sample_flight_samples;

    /// The shared line (`RateStage::both`) gives the bits of the two lines slid apart,
    /// before and after it is split: the sample flight as recorded (never split), with
    /// a stretch of its cruise given as ground speed (horizontal: split there, with
    /// points waiting between the stages), with scattered rows so, and with the first
    /// rows so (split at once).
    #[test]
    fn shared_line_gives_the_bits_of_the_separate_lines() {
        let ac = AircraftDatabase::embedded().get("A320").unwrap();
        let run = |samples: &[crate::trajectory::Sample], separate: bool| {
            let p = FlightProcessor::new(ac, 0.8 * ac.mtom_kg, TrajectoryOptions::default());
            let mut p = p.unwrap();
            if separate {
                p = p.with_separate_rate_lines();
            }
            let (out, summary) = run_all(p, samples);
            (out, format!("{summary:?}"))
        };
        let recorded = sample_flight_samples();
        let ground = |s: &mut crate::trajectory::Sample| {
            if let Speed::Mach(m) = s.speed {
                // About the ground speed of that Mach number in the cruise.
                s.speed = Speed::Ground(m * 295.0);
            }
        };
        let mut stretch = recorded.clone();
        stretch[2500..2900].iter_mut().for_each(ground);
        let mut scattered = recorded.clone();
        scattered.iter_mut().skip(3000).step_by(97).for_each(ground);
        let mut first = recorded.clone();
        first[..30].iter_mut().for_each(ground);
        for (name, samples) in [
            ("recorded", &recorded),
            ("stretch", &stretch),
            ("scattered", &scattered),
            ("first", &first),
        ] {
            let (shared, separate) = (run(samples, false), run(samples, true));
            assert_eq!(shared.1, separate.1, "{name}: summary");
            assert_eq!(shared.0.len(), samples.len(), "{name}");
            for (k, (a, b)) in shared.0.iter().zip(&separate.0).enumerate() {
                // Debug prints each float's shortest round trip: the same bits.
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "{name}: row {k}");
            }
        }
        // The stretch is flown on its ground speeds (its rows are not refused), with a
        // rate of climb and a true airspeed from them.
        let (out, _) = run(&stretch, false);
        let flown = out[2500..2900]
            .iter()
            .filter(|o| o.status.kind == StatusKind::Ok && o.true_airspeed_rate_m_s2.is_finite())
            .count();
        assert!(flown > 390, "{flown} of 400");
    }

    /// The sliding sums give the slope of a fit recomputed over the window, to rounding,
    /// over a long uneven series with a large time origin.
    #[test]
    fn sliding_sums_match_the_fit_recomputed_each_time() {
        let times: Vec<f64> = (0..3000)
            .map(|k| 1.7e9 + k as f64 + 0.3 * ((k * 7919) % 13) as f64 / 13.0)
            .collect();
        let x = |t: f64| 350.0 + 0.01 * (t - 1.7e9) + ((t * 3.1).sin() * 0.25).round();
        for half in [0.0, 2.5, 15.0, 1800.0] {
            let mut line = SlidingLine::<1>::new(half);
            let mut next = 0;
            let mut worst: f64 = 0.0;
            for &c in &times {
                while next < times.len() && times[next] - c <= half {
                    line.items.push_back((times[next], [x(times[next])]));
                    if line.origin_t.is_finite() {
                        line.add(times[next], [x(times[next])], 1.0);
                    }
                    next += 1;
                }
                // Same steps as `slide` without a window of entries.
                if !(line.origin_t.is_finite() && (c - line.origin_t).abs() <= half.max(1.0)) {
                    while line.items.front().is_some_and(|p| c - p.0 > half) {
                        line.items.pop_front();
                    }
                    line.rebase(c);
                }
                while let Some(&(t, v)) = line.items.front() {
                    if c - t <= half {
                        break;
                    }
                    line.items.pop_front();
                    line.add(t, v, -1.0);
                }
                let mut fit = LineFit::default();
                for &t in &times {
                    if (t - c).abs() <= half {
                        fit.add(t - c, x(t), 1.0);
                    }
                }
                match (fit.slope(), line.slope(c, 0)) {
                    (Some(a), Some(b)) => worst = worst.max((a - b).abs()),
                    (None, None) => {}
                    (a, b) => panic!("half {half} at {c}: {a:?} vs {b:?}"),
                }
            }
            assert!(worst < 1e-9, "half {half}: {worst}");
        }
    }
}
