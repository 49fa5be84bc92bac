//! Time and gap bookkeeping: which times are accepted (duplicates, rows out of order,
//! short runs stamped ahead), the typical sampling interval and the gaps.
//!
//! `TimeBook` owns the latest accepted times; it reads and marks the points waiting in
//! the processor's window (`Window`) when a run of rows turns out to be stamped ahead.

use super::process::{Window, MAX_FORWARD_GLITCH_ROWS};
use super::smoothing::median;
use super::status::{BadData, BadPoint, Context, Detail};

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
/// Largest accepted time magnitude, s (about 317 years from the origin; Unix times of
/// any record, and any relative time, are far inside). A time beyond is `invalid_time`:
/// no record has it, and the products of such times overflow.
pub const MAX_ABS_TIME_S: f64 = 1e10;

/// An accepted time and where its point is in the input.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Accepted {
    pub time_s: f64,
    pub index: u64,
}

/// Capacity of `RecentTimes`: `TYPICAL_INTERVALS` intervals.
const RECENT_TIMES: usize = TYPICAL_INTERVALS + 1;

/// The latest accepted times, newest last, in a fixed ring: the time order, the typical
/// sampling interval, the trust horizon and the forward-glitch test all read it.
#[derive(Debug, Default)]
pub(super) struct RecentTimes {
    items: [Accepted; RECENT_TIMES],
    start: usize,
    pub len: usize,
    /// Older accepted times exist than those kept.
    pub truncated: bool,
    /// How many of the newest intervals in a row have the bits of the newest one: when
    /// all have, that interval is the median without building the list (a regular
    /// record, every point).
    equal_run: usize,
    /// `typical_interval_s` of the times kept, found when they change (it is read
    /// twice per row).
    typical_s: Option<f64>,
    /// The newest interval, newest time minus the one before, s (with two or more kept
    /// times; found once per push).
    newest_interval_s: f64,
}

impl RecentTimes {
    fn push(&mut self, a: Accepted) {
        let interval = self.newest(0).map(|last| a.time_s - last.time_s);
        self.equal_run = match interval {
            Some(d) if self.len >= 2 && d.to_bits() == self.newest_interval_s.to_bits() => {
                self.equal_run + 1
            }
            Some(_) => 1,
            None => 0,
        };
        if let Some(d) = interval {
            self.newest_interval_s = d;
        }
        if self.len == RECENT_TIMES {
            self.start = (self.start + 1) % RECENT_TIMES;
            self.len -= 1;
            self.truncated = true;
        }
        self.items[(self.start + self.len) % RECENT_TIMES] = a;
        self.len += 1;
        self.equal_run = self.equal_run.min(self.len - 1);
        self.typical_s = self.median_interval_s();
    }

    fn pop(&mut self) -> Option<Accepted> {
        let a = self.newest(0)?;
        self.len -= 1;
        // Rare (a forward glitch): count the run again.
        let interval = |k: usize| -> Option<u64> {
            Some((self.newest(k)?.time_s - self.newest(k + 1)?.time_s).to_bits())
        };
        let first = interval(0);
        self.equal_run = match first {
            Some(_) => (0..self.len - 1)
                .take_while(|&k| interval(k) == first)
                .count(),
            None => 0,
        };
        if let Some(bits) = first {
            self.newest_interval_s = f64::from_bits(bits);
        }
        self.typical_s = self.median_interval_s();
        Some(a)
    }

    /// The `k`-th newest (0: the newest).
    pub fn newest(&self, k: usize) -> Option<Accepted> {
        (k < self.len).then(|| self.items[(self.start + self.len - 1 - k) % RECENT_TIMES])
    }

    /// Median of the intervals between the kept times (`None` with fewer than two).
    #[inline]
    pub fn typical_interval_s(&self) -> Option<f64> {
        self.typical_s
    }

    /// `typical_interval_s` found from the kept times.
    fn median_interval_s(&self) -> Option<f64> {
        let n = self.len.saturating_sub(1);
        // A regular record: every interval the same (the median, without sorting).
        if n > 0 && self.equal_run == n {
            return Some(self.newest_interval_s);
        }
        let mut d = [0.0; TYPICAL_INTERVALS];
        for (k, x) in d.iter_mut().enumerate().take(n) {
            *x = self.newest(k)?.time_s - self.newest(k + 1)?.time_s;
        }
        let d = &mut d[..n];
        match d.first() {
            Some(&first) if d.iter().all(|x| x.to_bits() == first.to_bits()) => Some(first),
            _ => median(d),
        }
    }
}

/// A point of a run taken as stamped ahead, as it was before.
#[derive(Debug, Clone, Copy)]
struct Unglitched {
    at: Accepted,
    air: Result<super::air::AirPoint, BadPoint>,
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

/// The time verdict of a new row.
pub(super) struct TimeVerdict {
    pub check: Result<(), BadPoint>,
    /// The row follows a gap.
    pub after_gap: bool,
    /// Its own time if accepted, else the latest accepted time (for the windows).
    pub t_order: f64,
}

/// The accepted times and the run of rows stamped ahead being judged.
pub(super) struct TimeBook {
    pub recent: RecentTimes,
    glitch: Option<GlitchRun>,
    smoothing_window_s: f64,
}

impl TimeBook {
    pub fn new(smoothing_window_s: f64) -> Self {
        TimeBook {
            recent: RecentTimes::default(),
            glitch: None,
            smoothing_window_s,
        }
    }

    /// The latest accepted time.
    pub fn last_time(&self) -> Option<f64> {
        self.recent.newest(0).map(|a| a.time_s)
    }

    /// Judges the time of the row about to be pushed as index `w.end()`.
    pub fn accept<T>(&mut self, t: f64, w: &mut Window<T>) -> TimeVerdict {
        let in_range = t.is_finite() && t.abs() <= MAX_ABS_TIME_S;
        if in_range {
            self.settle_glitch(t, w);
        }
        let check = if !in_range {
            Err(BadPoint::new(
                BadData::InvalidTime,
                "time_s",
                t,
                "-1e10..1e10 s, or an ISO 8601 time",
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
                Some(last) if t < last && !self.reject_forward_run(t, w) => Err(BadPoint {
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
        match check {
            Ok(()) => {
                let after_gap = self.is_gap(t, w);
                self.recent.push(Accepted {
                    time_s: t,
                    index: w.end(),
                });
                TimeVerdict {
                    check,
                    after_gap,
                    t_order: t,
                }
            }
            Err(_) => TimeVerdict {
                check,
                after_gap: false,
                t_order: self.last_time().unwrap_or(f64::NEG_INFINITY),
            },
        }
    }

    /// The shortest gap, s, for a typical sampling interval `typical_s`.
    fn gap_threshold_s(&self, typical_s: f64) -> f64 {
        self.smoothing_window_s
            .max(GAP_INTERVAL_FACTOR * typical_s)
            .max(GAP_MIN_S)
    }

    /// Whether the interval from the last accepted time to `t` is a gap: longer than the
    /// smoothing window, than `GAP_INTERVAL_FACTOR` typical intervals (the median of the
    /// latest ones) and than `GAP_MIN_S`. The second point of a record has no interval
    /// before it to compare with: it is judged by the window and `GAP_MIN_S` alone until
    /// the third arrives, then against the interval to the third.
    fn is_gap<T>(&mut self, t: f64, w: &mut Window<T>) -> bool {
        let Some(last) = self.recent.newest(0) else {
            return false;
        };
        let dt = t - last.time_s;
        if self.recent.len == 2 && !self.recent.truncated {
            if let Some(first) = self.recent.newest(1) {
                let gap = last.time_s - first.time_s > self.gap_threshold_s(dt);
                // Still waiting in the queue: the newest points are not trusted yet.
                if last.index >= w.next_derive {
                    w.entry_mut(last.index).after_gap = gap;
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
    fn reject_forward_run<T>(&mut self, t: f64, w: &mut Window<T>) -> bool {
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
            Some(a) if a.index >= w.next_spike => a.index,
            _ => return false,
        };
        let mut run = GlitchRun {
            rows: [None; MAX_FORWARD_GLITCH_ROWS],
            len: n,
            before_s,
            back: Accepted {
                time_s: t,
                index: w.end(),
            },
        };
        for slot in run.rows[..n].iter_mut().rev() {
            let Some(a) = self.recent.pop() else {
                return false;
            };
            let e = w.entry_mut(a.index);
            *slot = Some(Unglitched {
                at: a,
                air: e.air,
                after_gap: e.after_gap,
            });
            // Rows that may be ground rows without an air state are marked too: their
            // time would be used.
            if e.air.is_ok() || e.hint.on_ground_flag || e.hint.no_altitude {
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
        let from = (first - w.base) as usize;
        for e in w.queue[from..].iter_mut() {
            e.t_order = before_s;
        }
        self.glitch = Some(run);
        true
    }

    /// The row after one that took out a run stamped ahead (`t`, a valid time): if it
    /// is later than the run, the record follows the run after all (it was a gap and
    /// the row that came back was stamped back): put the run back, and make that row
    /// the outlier. Otherwise the run stays out.
    fn settle_glitch<T>(&mut self, t: f64, w: &mut Window<T>) {
        let Some(run) = self.glitch.take() else {
            return;
        };
        let rows = &run.rows[..run.len];
        let (Some(Some(first)), Some(Some(last))) = (rows.first(), rows.last()) else {
            return;
        };
        let untouched = first.at.index >= w.next_spike
            && self.recent.newest(0).map(|a| a.index) == Some(run.back.index);
        if t <= last.at.time_s || !untouched {
            return;
        }
        self.recent.pop();
        let back = w.entry_mut(run.back.index);
        if back.air.is_ok() || back.hint.on_ground_flag || back.hint.no_altitude {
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
        let (base, from) = (w.base, first.at.index);
        for u in rows.iter().flatten() {
            let e = w.entry_mut(u.at.index);
            e.air = u.air;
            e.after_gap = u.after_gap;
            self.recent.push(u.at);
        }
        // Each row is windowed at the latest accepted time at or before it again.
        let mut cur = run.before_s;
        let mut next = rows.iter().flatten().peekable();
        for (k, e) in w.queue[(from - base) as usize..].iter_mut().enumerate() {
            if let Some(u) = next.next_if(|u| u.at.index == from + k as u64) {
                cur = u.at.time_s;
            }
            e.t_order = cur;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The median of the kept intervals, built and sorted from scratch.
    fn median_from_scratch(r: &RecentTimes) -> Option<f64> {
        let mut d: Vec<f64> = (0..r.len.saturating_sub(1))
            .map(|k| r.newest(k).unwrap().time_s - r.newest(k + 1).unwrap().time_s)
            .collect();
        median(&mut d)
    }

    /// The running count of equal intervals gives the same typical interval as the
    /// median over the kept times, through regular runs, changes of rate, jitter and
    /// the pops of the forward-glitch test.
    #[test]
    fn running_equal_intervals_give_the_median() {
        let mut r = RecentTimes::default();
        let mut t = 1.7e9;
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut regular = 0;
        for step in 0..5000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            if step % 97 == 50 && r.len > 2 {
                r.pop();
            } else {
                t += match step / 400 % 4 {
                    0 => 1.0,
                    1 => 4.0,
                    2 if u < 0.1 => 1.7,
                    2 => 1.0,
                    _ => 0.5 + u,
                };
                r.push(Accepted {
                    time_s: t,
                    index: step as u64,
                });
            }
            let fast = r.typical_interval_s();
            assert_eq!(
                fast.map(f64::to_bits),
                median_from_scratch(&r).map(f64::to_bits),
                "step {step}"
            );
            regular += (r.equal_run == r.len.saturating_sub(1) && r.len > 1) as usize;
        }
        // The quick answer is the usual one.
        assert!(regular > 2000, "{regular}");
    }
}
