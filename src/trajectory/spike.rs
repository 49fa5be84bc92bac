//! The spike test: each point against a robust local line through its neighbours' raw
//! values (Theil–Sen), for small spikes of altitude and airspeed. Large altitude
//! bursts, whatever their length, are `garbage`'s.

use super::process::{Window, DEFAULT_SMOOTHING_WINDOW_S};
use super::smoothing::{robust_line_at_centre, robust_line_through, RobustLine};
use super::status::{BadData, BadPoint, Context, Detail};
use crate::batch::SimdCopy;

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

/// What the spike test reads of the point under test.
struct Quantities {
    flight_level: f64,
    speed_m_s: f64,
    horizontal: bool,
}

impl Quantities {
    fn of(a: &super::air::AirPoint) -> Self {
        Quantities {
            flight_level: a.flight_level,
            speed_m_s: a.speed_m_s,
            horizontal: a.horizontal,
        }
    }
}

/// The spike test's window and scratch space.
pub(super) struct SpikeTest {
    /// Smallest half-width of the window: half the smoothing window, at least
    /// `SPIKE_MIN_HALF_WINDOW_S`, s.
    pub min_half_s: f64,
    /// Half-width now: `min_half_s`, or `SPIKE_WINDOW_INTERVALS` typical sampling
    /// intervals (at most `SPIKE_MAX_HALF_WINDOW_S`) if longer, s.
    pub half_s: f64,
    /// (Δt, flight level, speed) each side, for the exact lines (`Side` holds them for
    /// the quick test).
    left: [(f64, f64, f64); SPIKE_MAX_PER_SIDE],
    right: [(f64, f64, f64); SPIKE_MAX_PER_SIDE],
    scratch: Vec<f64>,
    /// The last pair spans: a regularly sampled record has the same time offsets at
    /// every point, so they are computed once.
    spans: Option<PairSpans>,
    /// The pair spans of the full sides in the columns' order (`full_sides`).
    full_spans: Option<PairSpans>,
    /// The raw points (an air state, not on the ground by the flag) taken in so far,
    /// oldest first, while they are in the window: the neighbours are read from here
    /// instead of from the window's entries (most of which they are), one column per
    /// quantity, so that a side's neighbours are one slice of each.
    raw: RawColumns,
    /// The first window index not yet looked at for `raw`.
    raw_next: u64,
    /// Position in `raw` of the last point tested (tests go forward).
    cursor: usize,
    /// The quick test on full sides runs its AVX2 copy (`batch::SimdCopy::selected`).
    avx2: bool,
}

/// One side's nearest neighbours for the quick test, each series padded to
/// `SPIKE_MAX_PER_SIDE` with the nearest point's value.
#[derive(Debug, Clone, Copy)]
struct Side {
    n: usize,
    dt: [f64; SPIKE_MAX_PER_SIDE],
    flight_level: [f64; SPIKE_MAX_PER_SIDE],
    speed_m_s: [f64; SPIKE_MAX_PER_SIDE],
}

impl Side {
    const EMPTY: Side = Side {
        n: 0,
        dt: [0.0; SPIKE_MAX_PER_SIDE],
        flight_level: [0.0; SPIKE_MAX_PER_SIDE],
        speed_m_s: [0.0; SPIKE_MAX_PER_SIDE],
    };

    #[inline(always)]
    fn push(&mut self, dt: f64, p: &RawPoint) {
        let k = self.n;
        self.dt[k] = dt;
        self.flight_level[k] = p.flight_level;
        self.speed_m_s[k] = p.speed_m_s;
        self.n = k + 1;
    }

    /// The side of a point at `t`: the nearest `SPIKE_MAX_PER_SIDE` points whose time
    /// is `near` it, from `points` (nearest first) up to the first one `past` the
    /// window's edge; padded.
    fn scan(
        points: impl Iterator<Item = RawPoint>,
        t: f64,
        near: impl Fn(f64) -> bool,
        past: impl Fn(f64) -> bool,
    ) -> Side {
        let mut side = Side::EMPTY;
        for p in points {
            if side.n == SPIKE_MAX_PER_SIDE || past(p.t_order) {
                break;
            }
            if near(p.t_order) {
                side.push(p.t_order - t, &p);
            }
        }
        side.pad();
        side
    }

    /// Pads each series with its nearest point's value (as `padded`).
    #[inline(always)]
    fn pad(&mut self) {
        for k in 1..SPIKE_MAX_PER_SIDE {
            if k >= self.n {
                self.dt[k] = self.dt[0];
                self.flight_level[k] = self.flight_level[0];
                self.speed_m_s[k] = self.speed_m_s[0];
            }
        }
    }

    /// The points as (Δt, flight level, speed), nearest first.
    fn write_tuples(&self, out: &mut [(f64, f64, f64); SPIKE_MAX_PER_SIDE]) {
        for (k, o) in out.iter_mut().enumerate().take(self.n) {
            *o = (self.dt[k], self.flight_level[k], self.speed_m_s[k]);
        }
    }
}

/// A point the spike test can use as a neighbour: its window index, time and raw values.
#[derive(Debug, Clone, Copy)]
struct RawPoint {
    index: u64,
    t_order: f64,
    flight_level: f64,
    speed_m_s: f64,
}

/// The raw points as columns (`RawPoint`'s fields), a first-in, first-out queue like
/// `process::Queue`: taking the front moves a start index, and the columns are
/// compacted together once at least `RAW_COMPACT_AT` items, and as many as the live
/// ones, were let go of (amortised O(1), no allocation once grown).
#[derive(Debug, Default)]
struct RawColumns {
    start: usize,
    /// A point was taken in with an earlier time than the one before it (never seen:
    /// the accepted times increase; kept so that `full_sides` stays exact if one were).
    disordered: bool,
    index: Vec<u64>,
    t_order: Vec<f64>,
    flight_level: Vec<f64>,
    speed_m_s: Vec<f64>,
}

/// Items let go of at the front of `RawColumns` before they are removed.
const RAW_COMPACT_AT: usize = 512;

impl RawColumns {
    #[inline]
    fn push(&mut self, p: RawPoint) {
        if self.start >= RAW_COMPACT_AT && 2 * self.start >= self.index.len() {
            self.compact();
        }
        self.disordered |= self.t_order.last().is_some_and(|&u| p.t_order < u);
        self.index.push(p.index);
        self.t_order.push(p.t_order);
        self.flight_level.push(p.flight_level);
        self.speed_m_s.push(p.speed_m_s);
    }

    /// Removes the points let go of (rare: once per `RAW_COMPACT_AT` points or more).
    #[cold]
    #[inline(never)]
    fn compact(&mut self) {
        let s = self.start;
        self.index.drain(..s);
        self.t_order.drain(..s);
        self.flight_level.drain(..s);
        self.speed_m_s.drain(..s);
        self.start = 0;
    }

    /// Lets go of the points before window index `base`; returns how many.
    #[inline]
    fn pop_before(&mut self, base: u64) -> usize {
        let live = self.index.get(self.start..).unwrap_or(&[]);
        let n = live.iter().take_while(|&&j| j < base).count();
        self.start += n;
        n
    }

    /// Live point `k` (from the front).
    #[inline]
    fn at(&self, k: usize) -> RawPoint {
        let k = self.start + k;
        RawPoint {
            index: self.index[k],
            t_order: self.t_order[k],
            flight_level: self.flight_level[k],
            speed_m_s: self.speed_m_s[k],
        }
    }

    /// The number of live points.
    #[inline]
    fn len(&self) -> usize {
        self.index.len() - self.start
    }

    /// The live points `k..k + SPIKE_MAX_PER_SIDE` as (time, flight level, speed)
    /// columns, oldest first, if there are as many.
    #[inline]
    fn run_of(&self, k: usize) -> Option<[&[f64; SPIKE_MAX_PER_SIDE]; 3]> {
        let range = self.start + k..self.start + k + SPIKE_MAX_PER_SIDE;
        Some([
            self.t_order.get(range.clone())?.try_into().ok()?,
            self.flight_level.get(range.clone())?.try_into().ok()?,
            self.speed_m_s.get(range)?.try_into().ok()?,
        ])
    }
}

impl SpikeTest {
    pub fn new(smoothing_window_s: f64) -> Self {
        let min_half_s = (0.5 * smoothing_window_s).max(SPIKE_MIN_HALF_WINDOW_S);
        SpikeTest {
            min_half_s,
            half_s: min_half_s,
            left: [(0.0, 0.0, 0.0); SPIKE_MAX_PER_SIDE],
            right: [(0.0, 0.0, 0.0); SPIKE_MAX_PER_SIDE],
            scratch: Vec::with_capacity(SPIKE_MAX_PER_SIDE * SPIKE_MAX_PER_SIDE * 2),
            spans: None,
            full_spans: None,
            raw: RawColumns::default(),
            raw_next: 0,
            cursor: 0,
            avx2: SimdCopy::selected() >= SimdCopy::Avx2,
        }
    }

    /// The quick test's portable copy even where the processor has AVX2 (for the test
    /// that the copies agree).
    #[cfg(test)]
    pub fn portable(&mut self) {
        self.avx2 = false;
    }

    /// Follows the sampling: the window for a typical interval `typical_s`.
    pub fn follow(&mut self, typical_s: f64) {
        self.half_s = self
            .min_half_s
            .max((SPIKE_WINDOW_INTERVALS * typical_s).min(SPIKE_MAX_HALF_WINDOW_S));
    }

    /// The quick tests (flight level, speed) of the point at `cursor` in the columns
    /// (time `t`, flight level and speed `x_fl`, `x_speed`) when the
    /// `SPIKE_MAX_PER_SIDE` points on each side are all `near` it and none is past the
    /// window's edge (`past_left`, `past_right`: the sides `Side::scan` takes then), on
    /// the columns as they are (oldest first; no test depends on the order); `None`
    /// otherwise.
    #[inline]
    fn full_sides(
        &mut self,
        cursor: usize,
        t: f64,
        [x_fl, x_speed]: [f64; 2],
        near: impl Fn(f64) -> bool,
        past_left: impl Fn(f64) -> bool,
        past_right: impl Fn(f64) -> bool,
    ) -> Option<[bool; 2]> {
        let [lt, lfl, lsp] = self.raw.run_of(cursor.checked_sub(SPIKE_MAX_PER_SIDE)?)?;
        let [rt, rfl, rsp] = self.raw.run_of(cursor + 1)?;
        let taken = if self.raw.disordered {
            lt.iter()
                .fold(true, |all, &u| all & near(u) & !past_left(u))
                & rt.iter()
                    .fold(true, |all, &u| all & near(u) & !past_right(u))
        } else {
            // The times in order (lt[0] ≤ … ≤ lt[7] ≤ t ≤ rt[0] ≤ … ≤ rt[7]): `near`
            // and the edges are monotone in the time (rounding is monotone), so the
            // farthest point of each side decides them, and the nearest whether the
            // time is t's.
            let last = SPIKE_MAX_PER_SIDE - 1;
            near(lt[0])
                & !past_left(lt[0])
                & (lt[last] != t)
                & near(rt[last])
                & !past_right(rt[last])
                & (rt[0] != t)
        };
        if !taken {
            return None;
        }
        let columns = [lt, rt, lfl, rfl, lsp, rsp];
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where the processor has AVX2 and FMA.
            return unsafe {
                Self::quick_full_avx2(&mut self.full_spans, t, columns, [x_fl, x_speed])
            };
        }
        Self::quick_full(&mut self.full_spans, t, columns, [x_fl, x_speed])
    }

    /// `quick_full` compiled for AVX2 (a side's eight values in two instructions; the
    /// same operations, so the same verdicts).
    ///
    /// # Safety
    /// The processor must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn quick_full_avx2(
        full_spans: &mut Option<PairSpans>,
        t: f64,
        columns: [&[f64; SPIKE_MAX_PER_SIDE]; 6],
        x: [f64; 2],
    ) -> Option<[bool; 2]> {
        Self::quick_full(full_spans, t, columns, x)
    }

    /// The quick tests of `full_sides` on the columns (left and right times, flight
    /// levels, speeds) of the sides it takes.
    #[inline(always)]
    fn quick_full(
        full_spans: &mut Option<PairSpans>,
        t: f64,
        [lt, rt, lfl, rfl, lsp, rsp]: [&[f64; SPIKE_MAX_PER_SIDE]; 6],
        [x_fl, x_speed]: [f64; 2],
    ) -> Option<[bool; 2]> {
        let left_dt: [f64; SPIKE_MAX_PER_SIDE] = std::array::from_fn(|k| lt[k] - t);
        let right_dt: [f64; SPIKE_MAX_PER_SIDE] = std::array::from_fn(|k| rt[k] - t);
        match full_spans {
            Some(s) if same_bits(&s.left_dt, &left_dt) & same_bits(&s.right_dt, &right_dt) => {}
            _ => *full_spans = Some(PairSpans::new(left_dt, right_dt)),
        }
        let spans = full_spans.as_ref()?;
        let n = (SPIKE_MAX_PER_SIDE, SPIKE_MAX_PER_SIDE);
        Some([
            spans.surely_near_padded(lfl, rfl, n, x_fl, SPIKE_FLIGHT_LEVEL),
            spans.surely_near_padded(lsp, rsp, n, x_speed, SPIKE_SPEED_M_S),
        ])
    }

    /// Compares point `i` with the robust local line through its neighbours' raw
    /// values (Theil–Sen: median of the slopes of the pairs across the point, median
    /// intercept). A line, unlike the median of the neighbours, follows a steady climb or
    /// acceleration however the window is placed; the medians make it ignore a spike
    /// among the neighbours. With fewer than `SPIKE_MIN_PER_SIDE` neighbours on one side
    /// (the ends of a record, next to a gap) the line is the Theil–Sen line through all
    /// of them (at least `SPIKE_MIN_ONE_SIDE` on the other side), extrapolated to the
    /// point; with fewer, the point is `spike_unchecked`. The point must be farther from
    /// the line than `spike_allowance`; with neighbours on both sides, also farther from
    /// the lines through each side's (a corner, a step).
    pub fn test<T>(&mut self, w: &mut Window<T>, i: u64) {
        let idx = (i - w.base) as usize;
        let e = &w.queue[idx];
        let (t, a) = match e.raw() {
            Some(a) => (e.t_order, Quantities::of(a)),
            None => return,
        };
        let half = self.half_s;
        // Let go of the points the window has dropped, and take in those up to half the
        // window ahead: they are final (trusted, before the horizon), and the entries'
        // times never decrease, so none is missed or looked at twice.
        let gone = self.raw.pop_before(w.base);
        self.cursor = self.cursor.saturating_sub(gone);
        let mut j = self.raw_next.max(w.base);
        for e in w.entries(j, w.end()) {
            if e.t_order > t + half {
                break;
            }
            if let Some(b) = e.raw() {
                self.raw.push(RawPoint {
                    index: j,
                    t_order: e.t_order,
                    flight_level: b.flight_level,
                    speed_m_s: b.speed_m_s,
                });
            }
            j += 1;
        }
        self.raw_next = j;
        let live = self.raw.index.get(self.raw.start..).unwrap_or(&[]);
        let mut cursor = self.cursor;
        while live[cursor] < i {
            cursor += 1;
        }
        debug_assert_eq!(self.raw.at(cursor).index, i);
        self.cursor = cursor;
        // The nearest neighbours within the window each side, as the window's entries
        // would give them (the entries in between that are not raw points are skipped
        // there too).
        let near = |u: f64| (u - t).abs() <= half && u != t;
        let past_left = |u: f64| u < t - half;
        let past_right = |u: f64| u > t + half;
        // Most points (a regular record) have the most neighbours on each side, the
        // nearest ones in a row: tested at once on the columns, in their order.
        let full = self.full_sides(
            cursor,
            t,
            [a.flight_level, a.speed_m_s],
            near,
            past_left,
            past_right,
        );
        if full == Some([true, true]) {
            let e = &mut w.queue[idx];
            e.spike = None;
            e.spike_unchecked = false;
            return;
        }
        let (verdict, unchecked) = self.test_sides(t, &a, full);
        let e = &mut w.queue[idx];
        e.spike = verdict;
        e.spike_unchecked = unchecked;
    }

    /// The rest of `test` where the quick test on full sides did not pass the point
    /// (`full`: its verdicts if it ran): the sides as the window gives them, the quick
    /// test on them, then the exact lines. Returns the verdict and whether the point
    /// had too few neighbours to be tested. Out of line: few points come here.
    #[cold]
    #[inline(never)]
    fn test_sides(
        &mut self,
        t: f64,
        a: &Quantities,
        full: Option<[bool; 2]>,
    ) -> (Option<BadPoint>, bool) {
        let (half, cursor) = (self.half_s, self.cursor);
        let near = |u: f64| (u - t).abs() <= half && u != t;
        let past_left = |u: f64| u < t - half;
        let past_right = |u: f64| u > t + half;
        let raw = &self.raw;
        let left = Side::scan((0..cursor).rev().map(|k| raw.at(k)), t, near, past_left);
        let right = Side::scan(
            (cursor + 1..raw.len()).map(|k| raw.at(k)),
            t,
            near,
            past_right,
        );
        let (nl, nr) = (left.n, right.n);
        let mut verdict = None;
        let two_sided = nl >= SPIKE_MIN_PER_SIDE && nr >= SPIKE_MIN_PER_SIDE;
        let one_sided = !two_sided && nl.max(nr) >= SPIKE_MIN_ONE_SIDE;
        // The quick tests (two-sided only), both first: most points pass them, and then
        // the exact lines are not needed.
        let mut quick = [false; 2];
        if let Some(q) = full {
            // The same tests as below on the same points (in another order, which none
            // of them depends on).
            quick = q;
        } else if two_sided {
            match &self.spans {
                Some(s) if same_bits(&s.left_dt, &left.dt) & same_bits(&s.right_dt, &right.dt) => {}
                _ => self.spans = Some(PairSpans::new(left.dt, right.dt)),
            }
            if let Some(spans) = &self.spans {
                let n = (nl, nr);
                quick = [
                    spans.surely_near_padded(
                        &left.flight_level,
                        &right.flight_level,
                        n,
                        a.flight_level,
                        SPIKE_FLIGHT_LEVEL,
                    ),
                    spans.surely_near_padded(
                        &left.speed_m_s,
                        &right.speed_m_s,
                        n,
                        a.speed_m_s,
                        SPIKE_SPEED_M_S,
                    ),
                ];
            }
        }
        if (two_sided || one_sided) && !(quick[0] && quick[1]) {
            left.write_tuples(&mut self.left);
            right.write_tuples(&mut self.right);
            let (left, right) = (&self.left[..nl], &self.right[..nr]);
            let scratch = &mut self.scratch;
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
            for (q, (get, x, threshold, reason, field)) in tests.into_iter().enumerate() {
                let all = || left.iter().chain(right.iter()).map(|p| (p.0, get(p)));
                if quick[q] {
                    continue;
                }
                let line = if two_sided {
                    robust_line_at_centre(
                        left.iter().map(|p| (p.0, get(p))),
                        right.iter().map(|p| (p.0, get(p))),
                        scratch,
                    )
                } else {
                    robust_line_through(all(), scratch)
                };
                let Some(line) = line else { continue };
                let fit = line.at_centre;
                let off = (x - fit).abs();
                // The allowance is at least the threshold: most points need no more.
                if off <= threshold {
                    continue;
                }
                let allowed = spike_allowance(threshold, &line, all(), scratch);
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
                if two_sided && (leads_to_x(left, scratch) || leads_to_x(right, scratch)) {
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
        (verdict, !(two_sided || one_sided))
    }
}

/// The reciprocal time spans 1/(Δt_r − Δt_l) of the pairs across the centre, each side
/// padded to `SPIKE_MAX_PER_SIDE` with its nearest point (a repeated pair changes
/// neither the smallest nor the largest slope), for `surely_near_line`.
struct PairSpans {
    left_dt: [f64; SPIKE_MAX_PER_SIDE],
    right_dt: [f64; SPIKE_MAX_PER_SIDE],
    /// The extremes (lowest, highest) of `left_dt` and of `right_dt`.
    left_dt_range: (f64, f64),
    right_dt_range: (f64, f64),
    per_span: [[f64; SPIKE_MAX_PER_SIDE]; SPIKE_MAX_PER_SIDE],
    finite: bool,
}

/// Relative error allowed for a slope computed as Δx · (1/Δt) instead of Δx/Δt (two
/// roundings against one: under 2.5 units in the last place), with room to spare.
const SLOPE_ROUNDING: f64 = 8.0 * f64::EPSILON;

/// The lowest and the highest of the values of a padded side (the padding repeats a
/// real point, so they are the real points').
#[inline(always)]
fn extremes(v: &[f64; SPIKE_MAX_PER_SIDE]) -> (f64, f64) {
    // Pairwise, halves first: a short dependency chain.
    let mut lo = [0.0; SPIKE_MAX_PER_SIDE / 2];
    let mut hi = [0.0; SPIKE_MAX_PER_SIDE / 2];
    for k in 0..SPIKE_MAX_PER_SIDE / 2 {
        let (a, b) = (v[k], v[k + SPIKE_MAX_PER_SIDE / 2]);
        lo[k] = if b < a { b } else { a };
        hi[k] = if b > a { b } else { a };
    }
    let least = |a: f64, b: f64| if b < a { b } else { a };
    let most = |a: f64, b: f64| if b > a { b } else { a };
    let (lo01, lo23) = (least(lo[0], lo[1]), least(lo[2], lo[3]));
    let (hi01, hi23) = (most(hi[0], hi[1]), most(hi[2], hi[3]));
    (least(lo01, lo23), most(hi01, hi23))
}

/// Whether every value of two padded sides is finite, or conservatively not: their sum
/// is finite only if they all are (a NaN or an infinity makes it NaN or infinite; an
/// overflow of finite values says no too, which only sends the test the exact way).
#[inline(always)]
fn all_finite(a: &[f64; SPIKE_MAX_PER_SIDE], b: &[f64; SPIKE_MAX_PER_SIDE]) -> bool {
    let sum: f64 = a.iter().zip(b).map(|(x, y)| x + y).sum();
    sum.is_finite()
}

impl PairSpans {
    /// From the padded time offsets of each side.
    fn new(lt: [f64; SPIKE_MAX_PER_SIDE], rt: [f64; SPIKE_MAX_PER_SIDE]) -> Self {
        let mut per_span = [[0.0; SPIKE_MAX_PER_SIDE]; SPIKE_MAX_PER_SIDE];
        for (row, l) in per_span.iter_mut().zip(lt) {
            for (x, r) in row.iter_mut().zip(rt) {
                *x = 1.0 / (r - l);
            }
        }
        let finite = per_span
            .iter()
            .flatten()
            .all(|x| x.is_finite() && *x > 1e-100);
        PairSpans {
            left_dt: lt,
            right_dt: rt,
            left_dt_range: extremes(&lt),
            right_dt_range: extremes(&rt),
            per_span,
            finite,
        }
    }

    /// Whether the two-sided test's line (`robust_line_at_centre` through `left` and
    /// `right`) surely passes within `threshold` of `x` at the centre, shown without
    /// sorting: the median slope lies between the smallest and the largest pair slope
    /// (widened by `SLOPE_ROUNDING`), so each x − slope·Δt lies between its values at
    /// those two slopes (the same rounded operations, monotone in the slope), and the
    /// median of those values is at least c when at most (n − 1)/2 of the lower ends are
    /// below c (at most c likewise). The margin of 1e-9 of the threshold covers the
    /// rounding of x − fit. Most points of a record pass here; the others get the exact
    /// medians, so the verdicts are the same.
    ///
    /// The slopes are first bounded by the sides' extremes alone (`slope_bounds`: a
    /// handful of operations instead of every pair's slope), and the values at those
    /// slopes by the extremes too (`near_at_extremes`), which is enough where the
    /// record is level (cruise, most points); only if that does not show it are the
    /// points counted, and then the pair slopes computed.
    #[cfg(test)]
    fn surely_near_line(
        &self,
        left: &[(f64, f64, f64)],
        right: &[(f64, f64, f64)],
        get: impl Fn(&(f64, f64, f64)) -> f64,
        x: f64,
        threshold: f64,
    ) -> bool {
        let (lv, rv) = (padded(left, &get), padded(right, &get));
        self.surely_near_padded(&lv, &rv, (left.len(), right.len()), x, threshold)
    }

    /// `surely_near_line` on the padded values of each side (`n`: the real points).
    #[inline(always)]
    fn surely_near_padded(
        &self,
        lv: &[f64; SPIKE_MAX_PER_SIDE],
        rv: &[f64; SPIKE_MAX_PER_SIDE],
        (nl, nr): (usize, usize),
        x: f64,
        threshold: f64,
    ) -> bool {
        if !(self.finite && all_finite(lv, rv) && x.is_finite()) {
            return false;
        }
        let (lv_range, rv_range) = (extremes(lv), extremes(rv));
        let inner = threshold * (1.0 - 1e-9);
        let band = (x - inner, x + inner);
        if let Some(slopes) = widened(self.slope_bounds(lv_range, rv_range)) {
            if self.near_at_extremes(lv_range, rv_range, slopes, band)
                || self.near_at_slopes(lv, rv, (nl, nr), slopes, band)
            {
                return true;
            }
        }
        self.near_at_pair_slopes(lv, rv, (nl, nr), band)
    }

    /// The counting step with the extremes of the pair slopes themselves.
    #[inline(always)]
    fn near_at_pair_slopes(
        &self,
        lv: &[f64; SPIKE_MAX_PER_SIDE],
        rv: &[f64; SPIKE_MAX_PER_SIDE],
        n: (usize, usize),
        band: (f64, f64),
    ) -> bool {
        let mut lowest = [f64::INFINITY; SPIKE_MAX_PER_SIDE];
        let mut highest = [f64::NEG_INFINITY; SPIKE_MAX_PER_SIDE];
        for (row, &l) in self.per_span.iter().zip(lv) {
            for j in 0..SPIKE_MAX_PER_SIDE {
                let slope = (rv[j] - l) * row[j];
                lowest[j] = if slope < lowest[j] { slope } else { lowest[j] };
                highest[j] = if slope > highest[j] {
                    slope
                } else {
                    highest[j]
                };
            }
        }
        let low = lowest.iter().fold(f64::INFINITY, |a, &b| a.min(b));
        let high = highest.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
        match widened((low, high)) {
            Some(slopes) => self.near_at_slopes(lv, rv, n, slopes, band),
            None => false,
        }
    }

    /// Bounds on every pair slope (xr − xl)/(Δtr − Δtl) as `robust_line_at_centre`
    /// rounds it, from the extremes of each side's values (`lv`, `rv`: lowest, highest)
    /// and times: the numerator lies between min xr − max xl and max xr − min xl, the
    /// span (> 0) between the nearest points' and the farthest points', and rounding is
    /// monotone in each operand, so the rounded slope lies between the rounded quotients
    /// of those extremes. Looser than the pair slopes' own extremes where the record
    /// climbs or accelerates.
    #[inline(always)]
    fn slope_bounds(&self, (lv_lo, lv_hi): (f64, f64), (rv_lo, rv_hi): (f64, f64)) -> (f64, f64) {
        let ((lt_lo, lt_hi), (rt_lo, rt_hi)) = (self.left_dt_range, self.right_dt_range);
        let (span_min, span_max) = (rt_lo - lt_hi, rt_hi - lt_lo);
        let (rise_min, rise_max) = (rv_lo - lv_hi, rv_hi - lv_lo);
        (
            rise_min / if rise_min < 0.0 { span_min } else { span_max },
            rise_max / if rise_max > 0.0 { span_min } else { span_max },
        )
    }

    /// The counting step of `surely_near_line` with no point outside the band, shown
    /// from the extremes of each side (`lv`, `rv`: lowest, highest value) and of its
    /// times: v − slope·Δt, rounded, is monotone in v and in the product slope·Δt, and
    /// that product is monotone in Δt, so over a side it lies between its values at the
    /// extremes. A few operations instead of one per point.
    #[inline(always)]
    fn near_at_extremes(
        &self,
        (lv_lo, lv_hi): (f64, f64),
        (rv_lo, rv_hi): (f64, f64),
        (low, high): (f64, f64),
        (floor, ceiling): (f64, f64),
    ) -> bool {
        let ((lt_lo, lt_hi), (rt_lo, rt_hi)) = (self.left_dt_range, self.right_dt_range);
        let most = |a: f64, b: f64| if a > b { a } else { b };
        let least = |a: f64, b: f64| if a < b { a } else { b };
        // As `near_at_slopes` counts: left below at `low`, above at `high`; right below
        // at `high`, above at `low`.
        let left_lowest = lv_lo - most(low * lt_lo, low * lt_hi);
        let left_highest = lv_hi - least(high * lt_lo, high * lt_hi);
        let right_lowest = rv_lo - most(high * rt_lo, high * rt_hi);
        let right_highest = rv_hi - least(low * rt_lo, low * rt_hi);
        (left_lowest >= floor)
            & (right_lowest >= floor)
            & (left_highest <= ceiling)
            & (right_highest <= ceiling)
    }

    /// The counting step of `surely_near_line` for the slopes between `low` and `high`
    /// (already widened by `widened`), and the band (`floor`, `ceiling`) about x; `n`
    /// is the number of real points each side.
    #[inline(always)]
    fn near_at_slopes(
        &self,
        lv: &[f64; SPIKE_MAX_PER_SIDE],
        rv: &[f64; SPIKE_MAX_PER_SIDE],
        n: (usize, usize),
        (low, high): (f64, f64),
        (floor, ceiling): (f64, f64),
    ) -> bool {
        // x − slope·Δt at the two slopes; Δt < 0 on the left, where it grows with the
        // slope, > 0 on the right, where it falls. No NaN: every input is finite (an
        // overflow gives an infinity, compared as one).
        // Over the padded sides, the padding masked out: a fixed length, no branch.
        let (mut below, mut above) = (0usize, 0usize);
        if n == (SPIKE_MAX_PER_SIDE, SPIKE_MAX_PER_SIDE) {
            // Every point real (most tests): no mask, the same counts.
            for k in 0..SPIKE_MAX_PER_SIDE {
                let (tl, vl, tr, vr) = (self.left_dt[k], lv[k], self.right_dt[k], rv[k]);
                below += (vl - low * tl < floor) as usize + (vr - high * tr < floor) as usize;
                above += (vl - high * tl > ceiling) as usize + (vr - low * tr > ceiling) as usize;
            }
            let allowed = SPIKE_MAX_PER_SIDE - 1;
            return below <= allowed && above <= allowed;
        }
        for (k, (&t, &v)) in self.left_dt.iter().zip(lv).enumerate() {
            let real = (k < n.0) as usize;
            below += real & ((v - low * t < floor) as usize);
            above += real & ((v - high * t > ceiling) as usize);
        }
        for (k, (&t, &v)) in self.right_dt.iter().zip(rv).enumerate() {
            let real = (k < n.1) as usize;
            below += real & ((v - high * t < floor) as usize);
            above += real & ((v - low * t > ceiling) as usize);
        }
        let allowed = (n.0 + n.1 - 1) / 2;
        below <= allowed && above <= allowed
    }
}

/// Whether two padded series have the same bits: the spans of one are the spans of the
/// other (they are computed from the bits). One pass without branches, unlike `==`,
/// which stops at the first difference.
#[inline(always)]
fn same_bits(a: &[f64; SPIKE_MAX_PER_SIDE], b: &[f64; SPIKE_MAX_PER_SIDE]) -> bool {
    a.iter()
        .zip(b)
        .fold(0, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
        == 0
}

/// The slope bounds widened by `SLOPE_ROUNDING` (and the smallest normal), or `None`
/// if they are not finite.
#[inline(always)]
fn widened((low, high): (f64, f64)) -> Option<(f64, f64)> {
    let (low, high) = (
        low - low.abs() * SLOPE_ROUNDING - f64::MIN_POSITIVE,
        high + high.abs() * SLOPE_ROUNDING + f64::MIN_POSITIVE,
    );
    (low.is_finite() && high.is_finite()).then_some((low, high))
}

/// `get` of the nearest `SPIKE_MAX_PER_SIDE` points of a side (at least one), padded
/// with the nearest one's.
#[cfg(test)]
fn padded(
    points: &[(f64, f64, f64)],
    get: &impl Fn(&(f64, f64, f64)) -> f64,
) -> [f64; SPIKE_MAX_PER_SIDE] {
    let mut v = [get(&points[0]); SPIKE_MAX_PER_SIDE];
    for (x, p) in v.iter_mut().zip(points) {
        *x = get(p);
    }
    v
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;
    use crate::trajectory::input::Speed;
    use crate::trajectory::process::{run_all, FlightProcessor, TrajectoryOptions};
    use crate::trajectory::status::StatusKind;
    use crate::trajectory::synthetic::sample_flight_samples;

    /// The quick test's AVX2 copy (where the processor has it) gives the portable
    /// copy's results, bit for bit: the sample flight as recorded, and with spikes of
    /// altitude and speed added every 37 rows (over 100 found: both verdicts are seen).
    #[test]
    fn avx2_copy_gives_the_portable_results() {
        let ac = AircraftDatabase::embedded().get("A320").unwrap();
        let run = |samples: &[crate::trajectory::Sample], portable: bool| {
            let p = FlightProcessor::new(ac, 0.8 * ac.mtom_kg, TrajectoryOptions::default());
            let mut p = p.unwrap();
            if portable {
                p = p.with_portable_spike_test();
            }
            run_all(p, samples).0
        };
        let recorded = sample_flight_samples();
        let mut spiky = recorded.clone();
        for (k, s) in spiky.iter_mut().enumerate().skip(200).step_by(37) {
            if k % 2 == 0 {
                s.flight_level += 6.0;
            } else if let Speed::Mach(m) = s.speed {
                s.speed = Speed::Mach(m + 0.08);
            }
        }
        for (name, samples) in [("recorded", &recorded), ("spiky", &spiky)] {
            let (fast, portable) = (run(samples, false), run(samples, true));
            assert_eq!(fast.len(), samples.len(), "{name}");
            for (k, (a, b)) in fast.iter().zip(&portable).enumerate() {
                // Debug prints each float's shortest round trip: the same bits.
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "{name}: row {k}");
            }
        }
        let spikes = run(&spiky, false)
            .iter()
            .filter(|o| {
                matches!(
                    o.status.kind,
                    StatusKind::Bridged(BadData::SpikeAltitude | BadData::SpikeSpeed)
                )
            })
            .count();
        assert!(spikes > 100, "{spikes} spikes found");
    }

    /// The quick test never passes a point that the exact line puts farther than the
    /// threshold: random sides (regular and jittered times, quantised and noisy values,
    /// spikes among the neighbours, ties), points on and off the line.
    #[test]
    fn quick_test_never_passes_a_point_the_exact_line_rejects() {
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut unit = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut passed, mut near) = (0, 0);
        let mut scratch = Vec::new();
        for case in 0..20_000 {
            let slope = (unit() - 0.5) * 2.0;
            let noise = [0.0, 0.25, 1.0, 4.0][case % 4];
            let quantum = if case % 3 == 0 { 0.25 } else { 0.0 };
            let value = |t: f64, u: f64, spike: f64| {
                let v = 300.0 + slope * t + noise * (u - 0.5) + spike;
                if quantum > 0.0 {
                    (v / quantum).round() * quantum
                } else {
                    v
                }
            };
            let n_left = 2 + (unit() * 7.0) as usize;
            let n_right = 2 + (unit() * 7.0) as usize;
            let mut side = |sign: f64, n: usize| -> Vec<(f64, f64, f64)> {
                (1..=n)
                    .map(|k| {
                        let t = sign * (k as f64 + if case % 2 == 0 { 0.0 } else { 0.3 * unit() });
                        let spike = if unit() < 0.1 {
                            20.0 * (unit() - 0.5)
                        } else {
                            0.0
                        };
                        let v = value(t, unit(), spike);
                        (t, v, v)
                    })
                    .collect()
            };
            let left = side(-1.0, n_left);
            let right = side(1.0, n_right);
            let x = value(0.0, 0.5, 0.0) + (unit() - 0.5) * 8.0;
            let threshold = SPIKE_FLIGHT_LEVEL;
            let spans = PairSpans::new(padded(&left, &|p| p.0), padded(&right, &|p| p.0));
            let quick = spans.surely_near_line(&left, &right, |p| p.1, x, threshold);
            let line = robust_line_at_centre(
                left.iter().map(|p| (p.0, p.1)),
                right.iter().map(|p| (p.0, p.1)),
                &mut scratch,
            )
            .unwrap();
            let off = (x - line.at_centre).abs();
            if quick {
                passed += 1;
                assert!(off <= threshold, "{left:?} {right:?} x {x}: off {off}");
            }
            near += (off <= threshold) as usize;
        }
        // It passes a good share of the near points even in this noisy mix (about
        // half; nine in ten on the sample flight), so it is worth running.
        assert!(passed * 3 > near, "passed {passed} of {near}");
    }

    /// The test from the extremes passes only where every point, counted one by one as
    /// `near_at_slopes` counts them, is inside the band at both slopes: random sides
    /// (1 to 8 points, jittered times), slopes, bands and magnitudes, and points on the
    /// band's edges.
    #[test]
    fn extremes_pass_only_where_no_point_is_outside() {
        let mut seed = 0x6a09_e667_f3bc_c908_u64;
        let mut unit = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut passed = 0;
        for case in 0..50_000 {
            let scale = [1e-3, 1.0, 300.0, 1e6][case % 4];
            let slope = (unit() - 0.5) * 0.2 * scale;
            let mut side = |sign: f64| -> Vec<(f64, f64, f64)> {
                let n = 1 + (unit() * 8.0) as usize;
                (1..=n)
                    .map(|k| {
                        let t = sign * (k as f64 + 0.4 * (unit() - 0.5));
                        let v = 1.7e3 * scale + slope * t + 0.5 * scale * (unit() - 0.5);
                        (t, v, v)
                    })
                    .collect()
            };
            let (left, right) = (side(-1.0), side(1.0));
            let spans = PairSpans::new(padded(&left, &|p| p.0), padded(&right, &|p| p.0));
            let (lv, rv) = (padded(&left, &|p| p.1), padded(&right, &|p| p.1));
            let spread = (unit() * 0.02) * scale;
            let slopes = (slope - spread, slope + spread * unit());
            let x = 1.7e3 * scale + (unit() - 0.5) * scale;
            let inner = scale * unit();
            let band = (x - inner, x + inner);
            if !spans.near_at_extremes(extremes(&lv), extremes(&rv), slopes, band) {
                continue;
            }
            passed += 1;
            let (low, high) = slopes;
            for p in &left {
                assert!(
                    p.1 - low * p.0 >= band.0 && p.1 - high * p.0 <= band.1,
                    "{p:?}"
                );
            }
            for p in &right {
                assert!(
                    p.1 - high * p.0 >= band.0 && p.1 - low * p.0 <= band.1,
                    "{p:?}"
                );
            }
            let n = (left.len(), right.len());
            assert!(n.0 + n.1 < 2 || spans.near_at_slopes(&lv, &rv, n, slopes, band));
        }
        assert!(passed > 5_000, "{passed}");
    }

    /// The bounds from the sides' extremes hold every pair slope as
    /// `robust_line_at_centre` rounds it: random sides, 1 to 8 points each, jittered
    /// times, values from a line with noise and outliers, at magnitudes from 1e-3 to 1e6.
    #[test]
    fn slope_bounds_hold_every_pair_slope() {
        let mut seed = 0x853c_49e6_748f_ea9b_u64;
        let mut unit = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..20_000 {
            let scale = [1e-3, 1.0, 300.0, 1e6][case % 4];
            let slope = (unit() - 0.5) * 4.0 * scale;
            let mut side = |sign: f64| -> Vec<(f64, f64, f64)> {
                let n = 1 + (unit() * 8.0) as usize;
                (1..=n)
                    .map(|k| {
                        let t = sign * (k as f64 + 0.4 * (unit() - 0.5));
                        let outlier = if unit() < 0.1 { 50.0 * scale } else { 0.0 };
                        let v = 1.7e3 * scale + slope * t + scale * (unit() - 0.5) + outlier;
                        (t, v, v)
                    })
                    .collect()
            };
            let (left, right) = (side(-1.0), side(1.0));
            let spans = PairSpans::new(padded(&left, &|p| p.0), padded(&right, &|p| p.0));
            let (lv, rv) = (padded(&left, &|p| p.1), padded(&right, &|p| p.1));
            let (low, high) = spans.slope_bounds(extremes(&lv), extremes(&rv));
            for l in &left {
                for r in &right {
                    let s = (r.1 - l.1) / (r.0 - l.0);
                    assert!(low <= s && s <= high, "{low} <= {s} <= {high}");
                }
            }
        }
    }
}
