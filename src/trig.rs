//! Sine and cosine of angles in degrees, for the trajectory's wind triangle and the
//! latitude's gravity (Appendix A, Eq. 7): both at once, without the library call.
//!
//! The angle is reduced in degrees, where the reduction is exact: d − 90° q with q the
//! nearest integer to d/90 leaves |r| ≤ 45° with no rounding (r is a multiple of d's
//! last place and smaller than d). Only r is converted to radians, so large angles
//! lose nothing to the rounding of π (the library's `to_radians().sin()` rounds d·π/180
//! first: an error of ~|d| × 1e-18 rad, 1e-15 at 720°). On |x| ≤ π/4 the Taylor series
//! to x¹⁵ (sine) and x¹⁶ (cosine) are within 1e-16 of the functions (the next terms are
//! below 5e-17 there), evaluated by Horner's rule in x²: within about one unit in the
//! last place of the library's values (tested).

/// 1/n! with the sign of the series' term, for the polynomials in x².
const S3: f64 = -1.0 / 6.0;
const S5: f64 = 1.0 / 120.0;
const S7: f64 = -1.0 / 5040.0;
const S9: f64 = 1.0 / 362_880.0;
const S11: f64 = -1.0 / 39_916_800.0;
const S13: f64 = 1.0 / 6_227_020_800.0;
const S15: f64 = -1.0 / 1_307_674_368_000.0;
const C2: f64 = -0.5;
const C4: f64 = 1.0 / 24.0;
const C6: f64 = -1.0 / 720.0;
const C8: f64 = 1.0 / 40_320.0;
const C10: f64 = -1.0 / 3_628_800.0;
const C12: f64 = 1.0 / 479_001_600.0;
const C14: f64 = -1.0 / 87_178_291_200.0;
const C16: f64 = 1.0 / 20_922_789_888_000.0;

/// Above this magnitude, degrees, the library's functions take over (the reduction's
/// quotient stays far below 2⁵³ / 90 and the angle's last place below 1°).
const REDUCED_MAX_DEG: f64 = 1e15;

/// 1.5 × 2⁵²: x + this − this is x rounded to an integer for |x| < 2⁵¹.
const ROUNDING_SHIFT: f64 = 6_755_399_441_055_744.0;

/// sin x and cos x for |x| ≤ π/4 (radians).
#[inline(always)]
fn sin_cos_kernel(x: f64) -> (f64, f64) {
    let z = x * x;
    let s = S3 + z * (S5 + z * (S7 + z * (S9 + z * (S11 + z * (S13 + z * S15)))));
    let c = C4 + z * (C6 + z * (C8 + z * (C10 + z * (C12 + z * (C14 + z * C16)))));
    (x + x * z * s, 1.0 + z * (C2 + z * c))
}

/// (sin d, cos d) of an angle `deg` in degrees. Not-a-number and infinite angles give
/// NaN, as the library's functions do.
#[inline]
pub fn sin_cos_deg(deg: f64) -> (f64, f64) {
    // Huge, infinite and not-a-number angles: the library.
    if deg.abs() >= REDUCED_MAX_DEG || deg.is_nan() {
        return deg.to_radians().sin_cos();
    }
    if deg == 0.0 {
        // sin(±0) = ±0.
        return (deg, 1.0);
    }
    // The nearest integer (ties to even) without the library's `round`: below 2⁵¹,
    // adding 1.5 × 2⁵² leaves no fraction bits.
    let q = (deg / 90.0 + ROUNDING_SHIFT) - ROUNDING_SHIFT;
    // Exact (see the module's comment).
    let r = deg - 90.0 * q;
    let (s, c) = sin_cos_kernel(r.to_radians());
    match (q as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// [`sin_cos_deg`] of a finite angle below the reduction limit (1e15°), bit for bit,
/// without a branch: the same reduction, kernel and quadrant, the quadrant picked by
/// comparisons (q − 4⌊q/4⌋ is `(q as i64) & 3`, exactly), so that a loop over many
/// angles runs in the processor's vector lanes (the integration's gravity, Eq. 7).
#[inline(always)]
pub fn sin_cos_deg_lane(deg: f64) -> (f64, f64) {
    let q = (deg / 90.0 + ROUNDING_SHIFT) - ROUNDING_SHIFT;
    let (s, c) = sin_cos_kernel((deg - 90.0 * q).to_radians());
    let quadrant = q - 4.0 * (0.25 * q).floor();
    let (s, c) = if quadrant == 0.0 {
        (s, c)
    } else if quadrant == 1.0 {
        (c, -s)
    } else if quadrant == 2.0 {
        (-s, -c)
    } else {
        (-c, s)
    };
    // sin(±0) = ±0, as `sin_cos_deg` returns it.
    if deg == 0.0 {
        (deg, 1.0)
    } else {
        (s, c)
    }
}

/// [`sin_cos_deg`] of N angles, bit for bit, without a branch when every angle is below
/// the reduction limit (1e15°): the same reduction and kernel, the quadrant read from
/// the low bits of d/90 + 1.5 × 2⁵² (that sum's last bits are the nearest integer q's, in
/// two's complement: q mod 4 exactly) and applied with bit masks, so that a few angles
/// of one point (the trajectory's wind and latitude) share the processor's vector
/// lanes. A larger, infinite or not-a-number angle takes `sin_cos_deg` one by one.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
pub fn sin_cos_deg_each<const N: usize>(deg: [f64; N]) -> ([f64; N], [f64; N]) {
    // (False for NaN too.)
    if !deg.iter().all(|d| d.abs() < REDUCED_MAX_DEG) {
        let mut out = ([0.0; N], [0.0; N]);
        for k in 0..N {
            (out.0[k], out.1[k]) = sin_cos_deg(deg[k]);
        }
        return out;
    }
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    for k in 0..N {
        let shifted = deg[k] / 90.0 + ROUNDING_SHIFT;
        let q = shifted - ROUNDING_SHIFT;
        let (s, c) = sin_cos_kernel((deg[k] - 90.0 * q).to_radians());
        let quadrant = shifted.to_bits();
        // Quadrants 1 and 3 swap sine and cosine; the sine is negative in 2 and 3, the
        // cosine in 1 and 2 (`sin_cos_deg`'s table).
        let swap = 0u64.wrapping_sub(quadrant & 1);
        let (s, c) = (s.to_bits(), c.to_bits());
        let sin_bits = (s & !swap) | (c & swap);
        let cos_bits = (c & !swap) | (s & swap);
        let s = f64::from_bits(sin_bits ^ ((quadrant & 2) << 62));
        let c = f64::from_bits(cos_bits ^ ((quadrant.wrapping_add(1) & 2) << 62));
        // sin(±0) = ±0, as `sin_cos_deg` returns it.
        (sin[k], cos[k]) = if deg[k] == 0.0 { (deg[k], 1.0) } else { (s, c) };
    }
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place of `b` (a finite number).
    fn ulps(a: f64, b: f64) -> f64 {
        let e = b.abs().max(f64::MIN_POSITIVE);
        (a - b).abs() / (f64::from_bits(e.to_bits() + 1) - e)
    }

    fn angles() -> Vec<f64> {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut v = vec![
            0.0, -0.0, 45.0, -45.0, 90.0, 180.0, 270.0, 360.0, -90.0, 1e14,
        ];
        for _ in 0..400_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            // Tracks, headings, wind directions, their differences, latitudes.
            v.push(-720.0 + 1440.0 * u);
        }
        for k in -8..=8 {
            let edge = 45.0 * k as f64;
            v.push(f64::from_bits(edge.to_bits() + 1));
            v.push(f64::from_bits(edge.to_bits().max(1) - 1));
        }
        v
    }

    #[test]
    fn kernel_within_an_ulp_of_the_library() {
        // On the reduced range, the same radians: the polynomials against libm.
        let mut worst: f64 = 0.0;
        for d in angles() {
            let x = (d % 45.0).to_radians();
            let (s, c) = sin_cos_kernel(x);
            if x != 0.0 {
                worst = worst.max(ulps(s, x.sin()));
            }
            worst = worst.max(ulps(c, x.cos()));
        }
        assert!(worst <= 1.0, "{worst} ulp");
    }

    #[test]
    fn each_gives_the_bits_of_one_by_one() {
        // Random angles, the quadrant edges, ±0, and lanes beyond the reduction limit or
        // not numbers (which send the whole call one by one).
        let mut v = angles();
        v.extend([
            1e15,
            -1e15,
            1e14 + 0.5,
            f64::INFINITY,
            f64::NAN,
            4.5e15,
            -0.0,
            0.0,
        ]);
        for chunk in v.chunks_exact(4) {
            let deg = [chunk[0], chunk[1], chunk[2], chunk[3]];
            let (s, c) = sin_cos_deg_each(deg);
            for k in 0..4 {
                let (ls, lc) = sin_cos_deg(deg[k]);
                if deg[k].is_nan() || deg[k].is_infinite() {
                    assert!(s[k].is_nan() && c[k].is_nan());
                    continue;
                }
                assert_eq!(
                    (s[k].to_bits(), c[k].to_bits()),
                    (ls.to_bits(), lc.to_bits()),
                    "{}",
                    deg[k]
                );
            }
        }
    }

    #[test]
    fn degrees_agree_with_the_library() {
        // Whole angles: the library rounds d π/180 first, an error of up to half a last
        // place of the radians, so the absolute tolerance grows with |d|.
        for d in angles() {
            let (s, c) = sin_cos_deg(d);
            let (ls, lc) = d.to_radians().sin_cos();
            let tol = f64::EPSILON * (1.0 + d.to_radians().abs());
            assert!((s - ls).abs() <= tol, "sin {d}: {s} vs {ls}");
            assert!((c - lc).abs() <= tol, "cos {d}: {c} vs {lc}");
            assert!(s.abs() <= 1.0 && c.abs() <= 1.0);
        }
        // Exact where the values are.
        assert_eq!(sin_cos_deg(90.0), (1.0, -0.0));
        assert_eq!(sin_cos_deg(180.0).0, -0.0);
        assert_eq!(sin_cos_deg(-0.0).0.to_bits(), (-0.0f64).to_bits());
        assert!(sin_cos_deg(f64::NAN).0.is_nan() && sin_cos_deg(f64::INFINITY).1.is_nan());
    }
}
