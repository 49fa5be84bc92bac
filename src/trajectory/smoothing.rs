//! Derivatives of noisy, irregularly sampled series: a centred local linear regression.
//!
//! The slope of the least-squares line through the points within ±w/2 seconds of a point
//! is its derivative. For evenly spaced data this is the first-order Savitzky–Golay
//! differentiator; unlike a finite difference it averages the noise down as w^(-3/2)
//! (a 1 Hz series quantised to q has a slope noise ≈ q/√12 · √(12/w³)), and it handles
//! gaps and uneven spacing because it works in seconds, not in samples. The window is
//! one-sided at the ends of the record and next to gaps longer than w/2.
//!
//! Spikes are found before the fit by comparing each point with a robust line through
//! its neighbours (`robust_line_at_centre`): a line follows a steady climb or
//! acceleration even where the window is lopsided, and its medians ignore a spike
//! among the neighbours.

/// Weighted least-squares line accumulator in (Δt, x), Δt relative to the centre.
#[derive(Debug, Clone, Copy, Default)]
pub struct LineFit {
    s0: f64,
    s1: f64,
    s2: f64,
    sx: f64,
    stx: f64,
}

impl LineFit {
    #[inline]
    pub fn add(&mut self, dt: f64, x: f64, weight: f64) {
        self.s0 += weight;
        self.s1 += weight * dt;
        self.s2 += weight * dt * dt;
        self.sx += weight * x;
        self.stx += weight * dt * x;
    }

    /// Slope dx/dt, or `None` with fewer than two distinct times.
    #[inline]
    pub fn slope(&self) -> Option<f64> {
        let det = self.s0 * self.s2 - self.s1 * self.s1;
        if self.s0 > 0.0 && det > 1e-12 * self.s0 * self.s2.max(1e-300) {
            Some((self.s0 * self.stx - self.s1 * self.sx) / det)
        } else {
            None
        }
    }
}

/// Weight of a point at `dt` from the centre in a window of half-width `half_s`.
///
/// Uniform weights: for the same window they give the smallest slope variance of any
/// linear fit, and the bias at the corners of a speed schedule stays below the noise for
/// the windows that remove the noise (see docs/flight.md for the measurements).
#[inline]
pub fn window_weight(dt: f64, half_s: f64) -> f64 {
    if dt.abs() <= half_s {
        1.0
    } else {
        0.0
    }
}

/// A robust line in (Δt, x): its value at the centre (Δt = 0) and its slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustLine {
    pub at_centre: f64,
    pub slope: f64,
}

impl RobustLine {
    /// The median distance of `points` from the line: the scatter of the points the
    /// line was fitted to about it (their median absolute deviation, since the
    /// intercept is the median). 0 for points on a line; a spike among them moves it
    /// little. NaN if `points` is empty.
    pub fn scatter(&self, points: impl Iterator<Item = (f64, f64)>, scratch: &mut Vec<f64>) -> f64 {
        scratch.clear();
        scratch.extend(points.map(|(t, x)| (x - self.at_centre - self.slope * t).abs()));
        median(scratch).unwrap_or(f64::NAN)
    }
}

/// The robust line through points before (`left`, Δt < 0) and after (`right`, Δt > 0)
/// the centre: the Theil–Sen line, with the slope the median of the slopes of every
/// pair across the centre and the intercept the median of x − slope·Δt. A point far
/// off (a spike) moves neither median much, so it cannot make its neighbours look like
/// spikes. `None` if either side is empty.
pub fn robust_line_at_centre(
    left: impl Iterator<Item = (f64, f64)> + Clone,
    right: impl Iterator<Item = (f64, f64)> + Clone,
    scratch: &mut Vec<f64>,
) -> Option<RobustLine> {
    scratch.clear();
    for (tl, xl) in left.clone() {
        for (tr, xr) in right.clone() {
            scratch.push((xr - xl) / (tr - tl));
        }
    }
    let slope = median(scratch)?;
    scratch.clear();
    scratch.extend(left.chain(right).map(|(t, x)| x - slope * t));
    let at_centre = median(scratch)?;
    Some(RobustLine { at_centre, slope })
}

/// The Theil–Sen line through `points` (Δt ≠ 0, on one side of the centre or both):
/// slope the median of the slopes of every pair, intercept the median of x − slope·Δt;
/// its value at the centre is an extrapolation when all points are on one side. For
/// the spike test where one side has too few points for `robust_line_at_centre`:
/// fewer than 29 % of points far off move neither median much. `None` with fewer than
/// two distinct times.
pub fn robust_line_through(
    points: impl Iterator<Item = (f64, f64)> + Clone,
    scratch: &mut Vec<f64>,
) -> Option<RobustLine> {
    scratch.clear();
    for (k, (ta, xa)) in points.clone().enumerate() {
        for (tb, xb) in points.clone().skip(k + 1) {
            if tb != ta {
                scratch.push((xb - xa) / (tb - ta));
            }
        }
    }
    let slope = median(scratch)?;
    scratch.clear();
    scratch.extend(points.map(|(t, x)| x - slope * t));
    let at_centre = median(scratch)?;
    Some(RobustLine { at_centre, slope })
}

/// Median of a small scratch slice (reordered in place, in linear time); `None` if
/// empty. The selection runs on integer keys in `f64::total_cmp` order (cheaper
/// comparisons than floats'; the same order).
pub fn median(values: &mut [f64]) -> Option<f64> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    for x in values.iter_mut() {
        *x = f64::from_bits(order_key(*x) as u64);
    }
    let mut keys = [0i64; 64];
    let (lower, mid) = if n <= keys.len() {
        let keys = &mut keys[..n];
        for (k, x) in keys.iter_mut().zip(values.iter()) {
            *k = x.to_bits() as i64;
        }
        let (lower, mid, _) = keys.select_nth_unstable(n / 2);
        (lower.iter().copied().max(), *mid)
    } else {
        let (lower, mid, _) = values.select_nth_unstable_by_key(n / 2, |x| x.to_bits() as i64);
        (
            lower.iter().map(|x| x.to_bits() as i64).max(),
            mid.to_bits() as i64,
        )
    };
    let mid = from_order_key(mid);
    Some(match (n % 2, lower) {
        (0, Some(below)) => 0.5 * (from_order_key(below) + mid),
        _ => mid,
    })
}

/// Key of a float whose integer order is `f64::total_cmp`'s (an involution: applied
/// twice it gives the bits back).
#[inline(always)]
fn order_key(x: f64) -> i64 {
    let b = x.to_bits() as i64;
    b ^ ((((b >> 63) as u64) >> 1) as i64)
}

#[inline(always)]
fn from_order_key(k: i64) -> f64 {
    f64::from_bits(order_key(f64::from_bits(k as u64)) as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_a_line_with_uneven_spacing() {
        let mut f = LineFit::default();
        for &t in &[-7.0, -3.0, -2.5, 0.0, 4.0, 6.5] {
            f.add(t, 3.0 + 0.25 * t, 1.0);
        }
        assert!((f.slope().unwrap() - 0.25).abs() < 1e-12);
        let mut one = LineFit::default();
        one.add(0.0, 1.0, 1.0);
        assert!(one.slope().is_none());
    }

    #[test]
    fn quantisation_noise_falls_with_the_window() {
        // A ramp of 0.37 quanta per second, quantised: 1 Hz differences are 0 or 1 quantum
        // (errors of ±0.6), while a 31-point centred fit has q/√12·√(12/w³) ≈ 0.0058.
        let slope = 0.37;
        let x = |t: f64| (slope * t).round();
        let slope_at = |c: f64, half: f64| {
            let mut f = LineFit::default();
            let mut t = c - half;
            while t <= c + half {
                f.add(t - c, x(t), 1.0);
                t += 1.0;
            }
            f.slope().unwrap()
        };
        let worst = |half: f64| {
            (100..400)
                .map(|c| (slope_at(c as f64, half) - slope).abs())
                .fold(0.0, f64::max)
        };
        // Worst of 300 points: below 4σ for the fit, more than half a quantum per second
        // for the raw differences.
        assert!(worst(15.0) < 0.024, "{}", worst(15.0));
        assert!(worst(0.5) > 0.5, "{}", worst(0.5));
    }

    #[test]
    fn robust_line_follows_a_trend_and_ignores_a_spike() {
        let mut scratch = Vec::new();
        // Lopsided window on a ramp: 2 points before, 15 after; the median would be
        // 6.5 s ahead, the line is exact.
        let ramp = |t: f64| 100.0 + 0.5 * t;
        let left: Vec<(f64, f64)> = (1..=2).map(|k| (-(k as f64), ramp(-(k as f64)))).collect();
        let mut right: Vec<(f64, f64)> = (1..=15).map(|k| (k as f64, ramp(k as f64))).collect();
        let at = |l: &[(f64, f64)], r: &[(f64, f64)], s: &mut Vec<f64>| {
            robust_line_at_centre(l.iter().copied(), r.iter().copied(), s)
                .map_or(f64::NAN, |line| line.at_centre)
        };
        assert!((at(&left, &right, &mut scratch) - 100.0).abs() < 1e-12);
        // A 12-unit spike among the neighbours moves it by nothing.
        right[3].1 += 12.0;
        assert!((at(&left, &right, &mut scratch) - 100.0).abs() < 1e-12);
        assert!(at(&[], &right, &mut scratch).is_nan());
    }

    #[test]
    fn one_sided_robust_line_extrapolates_and_ignores_a_spike() {
        let mut scratch = Vec::new();
        let ramp = |t: f64| 100.0 + 0.5 * t;
        // Eight points after the centre only, one of them 12 units off; one before.
        let mut right: Vec<(f64, f64)> = (1..=8).map(|k| (k as f64, ramp(k as f64))).collect();
        right[2].1 += 12.0;
        let at = |p: &[(f64, f64)], s: &mut Vec<f64>| {
            robust_line_through(p.iter().copied(), s).map_or(f64::NAN, |line| line.at_centre)
        };
        assert!((at(&right, &mut scratch) - 100.0).abs() < 1e-12);
        let mut both = right.clone();
        both.push((-1.0, ramp(-1.0) - 40.0));
        assert!((at(&both, &mut scratch) - 100.0).abs() < 1e-12);
        assert!(at(&right[..1], &mut scratch).is_nan());
    }

    #[test]
    fn median_of_small_sets() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&mut []), None);
    }
}
