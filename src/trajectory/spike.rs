//! The spike test: each point against a robust local line through its neighbours' raw
//! values (Theil–Sen), for small spikes of altitude and airspeed. Large altitude
//! bursts, whatever their length, are `garbage`'s.

use super::process::{Entry, Window, DEFAULT_SMOOTHING_WINDOW_S};
use super::smoothing::{robust_line_at_centre, robust_line_through, RobustLine};
use super::status::{BadData, BadPoint, Context, Detail};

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

/// The spike test's window and scratch space.
pub(super) struct SpikeTest {
    /// Smallest half-width of the window: half the smoothing window, at least
    /// `SPIKE_MIN_HALF_WINDOW_S`, s.
    pub min_half_s: f64,
    /// Half-width now: `min_half_s`, or `SPIKE_WINDOW_INTERVALS` typical sampling
    /// intervals (at most `SPIKE_MAX_HALF_WINDOW_S`) if longer, s.
    pub half_s: f64,
    /// (Δt, flight level, speed) each side, and the pair slopes.
    left: Vec<(f64, f64, f64)>,
    right: Vec<(f64, f64, f64)>,
    scratch: Vec<f64>,
}

impl SpikeTest {
    pub fn new(smoothing_window_s: f64) -> Self {
        let min_half_s = (0.5 * smoothing_window_s).max(SPIKE_MIN_HALF_WINDOW_S);
        SpikeTest {
            min_half_s,
            half_s: min_half_s,
            left: Vec::with_capacity(SPIKE_MAX_PER_SIDE),
            right: Vec::with_capacity(SPIKE_MAX_PER_SIDE),
            scratch: Vec::with_capacity(SPIKE_MAX_PER_SIDE * SPIKE_MAX_PER_SIDE * 2),
        }
    }

    /// Follows the sampling: the window for a typical interval `typical_s`.
    pub fn follow(&mut self, typical_s: f64) {
        self.half_s = self
            .min_half_s
            .max((SPIKE_WINDOW_INTERVALS * typical_s).min(SPIKE_MAX_HALF_WINDOW_S));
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
        let (t, a) = match w.queue[idx].raw() {
            Some(a) => (w.queue[idx].t_order, *a),
            None => return,
        };
        let half = self.half_s;
        let (left, right) = (&mut self.left, &mut self.right);
        left.clear();
        right.clear();
        let near = |e: &Entry<T>| match e.raw() {
            Some(b) if (e.t_order - t).abs() <= half && e.t_order != t => {
                Some((e.t_order - t, b.flight_level, b.speed_m_s))
            }
            _ => None,
        };
        for e in w.queue.range(..idx).rev() {
            if left.len() == SPIKE_MAX_PER_SIDE || e.t_order < t - half {
                break;
            }
            left.extend(near(e));
        }
        for e in w.queue.range(idx + 1..) {
            if right.len() == SPIKE_MAX_PER_SIDE || e.t_order > t + half {
                break;
            }
            right.extend(near(e));
        }
        let scratch = &mut self.scratch;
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
        w.queue[idx].spike = verdict;
        w.queue[idx].spike_unchecked = !(two_sided || one_sided);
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
