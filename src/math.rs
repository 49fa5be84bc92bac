//! `exp` and `ln` written without branches or library calls, so that a loop over many
//! points that uses them compiles to SIMD instructions (the batch path, `lanes`).
//!
//! The platform's `f64::exp`/`f64::ln` are calls into libm, which stop the compiler
//! from vectorising the loop around them. These use the classic reductions
//! (x = n ln 2 + r for `exp`, x = 2ᵉ (1 + f) for `ln`), carry ln 2 in two parts so that
//! the reduction is exact, and evaluate the Taylor series to below half an ulp.
//! Measured against the platform's libm: within 1 ulp over the whole double range
//! (tests below). Special values follow IEEE 754: `exp(±inf)`, `ln(0)`, `ln(x < 0)`,
//! NaN in → NaN out, subnormal inputs and results handled.
//!
//! The same functions serve the one-point path, so a batch gives bit-for-bit the
//! numbers `evaluate` gives.

/// ln 2 in two parts: the high part has 32 significant bits, so n·LN2_HI is exact for
/// |n| < 2²¹ and the reduction adds no rounding error.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000); // 0.693147180369123816490
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76); // 1.90821492927058770002e-10
/// 1.5·2⁵²: adding it rounds a double of magnitude < 2⁵¹ to an integer in the low bits.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
/// exp overflows above ln(f64::MAX) and reaches 0 below ln(2⁻¹⁰⁷⁵); clamping to just
/// beyond both keeps n in range while giving inf and 0 naturally.
const EXP_MAX_ARG: f64 = 710.0;
const EXP_MIN_ARG: f64 = -746.0;

/// Taylor coefficients of (eʳ − 1 − r)/r², 1/(k + 2)! for k = 0..=11.
const EXP_TAYLOR_TAIL: [f64; 12] = [
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5_040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// Coefficients 2/(2k + 3), k = 0..=8, of R(z)/z in `ln`, constant term first.
const LN_SERIES: [f64; 9] = [
    2.0 / 3.0,
    2.0 / 5.0,
    2.0 / 7.0,
    2.0 / 9.0,
    2.0 / 11.0,
    2.0 / 13.0,
    2.0 / 15.0,
    2.0 / 17.0,
    2.0 / 19.0,
];

/// The polynomial Σ cₖ xᵏ by Estrin's scheme: pairs c₂ⱼ + c₂ⱼ₊₁ x combined with x², x⁴,
/// x⁸ in a tree: a few more products than Horner's rule (and different rounding,
/// tested below) but a dependency chain of depth log₂ K instead of K, so one point
/// alone is not held up by the latency of 13 dependent multiply-adds. K ≤ 16. Terms
/// beyond c_{K−1} are left out of the tree, not added as zeros: the compiler may not
/// drop a 0 · x (it is NaN for an infinite x), so each would cost a product and a sum.
#[inline(always)]
fn estrin<const K: usize>(c: &[f64; K], x: f64) -> f64 {
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    // (The conditions are constants: each `K` compiles to its own straight tree.)
    let pair = |j: usize| {
        if 2 * j + 1 < K {
            c[2 * j] + c[2 * j + 1] * x
        } else {
            c[2 * j]
        }
    };
    // Pairs 2j and 2j + 1 (the first must exist).
    let quad = |j: usize| {
        if 4 * j + 2 < K {
            pair(2 * j) + pair(2 * j + 1) * x2
        } else {
            pair(2 * j)
        }
    };
    if K <= 4 {
        quad(0)
    } else {
        let low = quad(0) + quad(1) * x4;
        if K <= 8 {
            low
        } else if K <= 12 {
            low + quad(2) * x8
        } else {
            low + (quad(2) + quad(3) * x4) * x8
        }
    }
}

/// 2ⁿ for an integer n in −1022..=1023 held as the low bits of `ROUND_MAGIC + n`.
#[inline(always)]
fn power_of_two(n_rounded_magic: f64) -> f64 {
    let n = n_rounded_magic
        .to_bits()
        .wrapping_sub(ROUND_MAGIC.to_bits());
    f64::from_bits(n.wrapping_add(1023) << 52)
}

/// eˣ = 2ⁿ p: n (as `ROUND_MAGIC + n`, and as a double) and p, for a finite or NaN x.
#[inline(always)]
fn exp_parts(x: f64) -> (f64, f64, f64) {
    let n_magic = x * std::f64::consts::LOG2_E + ROUND_MAGIC;
    let n = n_magic - ROUND_MAGIC;
    // |r| ≤ ln 2 / 2 (+ a rounding): the Taylor series to r¹³ is exact to 3e-18.
    let r = (x - n * LN2_HI) - n * LN2_LO;
    // 1 + r + r² tail: the two leading terms added last, so the tree's rounding
    // errors are those of a term below 0.07.
    let p = 1.0 + (r + r * r * estrin(&EXP_TAYLOR_TAIL, r));
    (n_magic, n, p)
}

/// eˣ, within 1 ulp of the correctly rounded value.
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    // (clamp keeps NaN, which flows through to a NaN result.)
    let (_, n, p) = exp_parts(x.clamp(EXP_MIN_ARG, EXP_MAX_ARG));
    // 2ⁿ as two factors so that n up to 1025 and down to −1075 stay representable;
    // a subnormal result is rounded once, in the last product.
    let half = ((n * 0.5) + ROUND_MAGIC) - ROUND_MAGIC;
    p * power_of_two(half + ROUND_MAGIC) * power_of_two((n - half) + ROUND_MAGIC)
}

/// Arguments of [`exp_normal`]: within them eˣ is a normal double.
const EXP_NORMAL_MIN_ARG: f64 = -708.0;
const EXP_NORMAL_MAX_ARG: f64 = 709.0;

/// eˣ for −708 ≤ x ≤ 709, where the result is a normal double: the bits of [`exp`]
/// (both products by powers of two are exact there, so one gives the same), with one
/// scaling instead of two. Outside, the value at the nearer end (not 0 or inf); NaN
/// gives NaN. For the model's powers (Eqs 27, 33, 50), whose arguments its checked
/// inputs keep far inside.
#[inline(always)]
pub fn exp_normal(x: f64) -> f64 {
    let (n_magic, _, p) = exp_parts(x.clamp(EXP_NORMAL_MIN_ARG, EXP_NORMAL_MAX_ARG));
    p * power_of_two(n_magic)
}

const SQRT_2: f64 = std::f64::consts::SQRT_2;
/// Sign-free mantissa mask and the exponent bits of 1.0.
const MANTISSA_MASK: u64 = (1 << 52) - 1;
const ONE_BITS: u64 = 0x3ff0_0000_0000_0000;
/// The smallest normal double; below it the input is scaled by 2⁵⁴ first.
const MIN_NORMAL: f64 = f64::MIN_POSITIVE;
const TWO_POW_54: f64 = 18_014_398_509_481_984.0;

/// ln x, within 1 ulp of the correctly rounded value.
#[inline(always)]
pub fn ln(x: f64) -> f64 {
    let subnormal = x < MIN_NORMAL;
    let scaled = if subnormal { x * TWO_POW_54 } else { x };
    let value = ln_of_normal(scaled, if subnormal { 1023.0 + 54.0 } else { 1023.0 });
    // IEEE special values: ln(±0) = −inf, ln(x < 0) = NaN, ln(inf) = inf, NaN → NaN.
    if x == 0.0 {
        f64::NEG_INFINITY
    } else if x < 0.0 {
        f64::NAN
    } else if x == f64::INFINITY || x.is_nan() {
        x
    } else {
        value
    }
}

/// ln x for a positive normal x: the bits of [`ln`], without its subnormal scaling
/// and special values; NaN for any other x (0, subnormal, negative, inf, NaN). For the
/// model's powers (Eqs 27, 33, 50), whose arguments its checked inputs keep normal.
#[inline(always)]
pub fn ln_normal(x: f64) -> f64 {
    let value = ln_of_normal(x, 1023.0);
    if (MIN_NORMAL..=f64::MAX).contains(&x) {
        value
    } else {
        f64::NAN
    }
}

/// ln of `scaled` = 2^(exponent field − `bias`) (1 + f), a positive normal double.
#[inline(always)]
fn ln_of_normal(scaled: f64, bias: f64) -> f64 {
    let bits = scaled.to_bits();
    // The biased exponent as a double, without an integer-to-float conversion (which
    // AVX2 lacks for 64-bit lanes): OR it into the mantissa of 2⁵².
    let exponent_field =
        f64::from_bits((bits >> 52) | 0x4330_0000_0000_0000) - 4_503_599_627_370_496.0;
    let mut e = exponent_field - bias;
    // Mantissa in [1, 2), then moved to [√½, √2) so that |f| ≤ 0.4143.
    let mut m = f64::from_bits((bits & MANTISSA_MASK) | ONE_BITS);
    let big = m > SQRT_2;
    m = if big { m * 0.5 } else { m };
    e = if big { e + 1.0 } else { e };
    let f = m - 1.0;
    // ln(1 + f) = f − f²/2 + s (f²/2 + R), s = f/(2 + f), R = Σ 2 s²ᵏ/(2k + 1):
    // the leading term f is exact, so the error is the series' rounding (< ½ ulp).
    let s = f / (2.0 + f);
    let z = s * s;
    let r = z * estrin(&LN_SERIES, z);
    let half_f_squared = 0.5 * f * f;
    e * LN2_HI - ((half_f_squared - (s * (half_f_squared + r) + e * LN2_LO)) - f)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// xʸ as the model computes its powers (Eqs 33, 50): exp(y ln x).
    fn powf(x: f64, y: f64) -> f64 {
        exp(y * ln(x))
    }

    /// Distance in ulps between two finite doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// A repeatable pseudo-random sequence (xorshift64*), uniform in [0, 1).
    pub(crate) fn uniform(n: usize, seed: u64) -> impl Iterator<Item = f64> {
        let mut s = seed;
        (0..n).map(move |_| {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            (s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        })
    }

    #[test]
    fn exp_is_within_one_ulp_of_libm_over_the_normal_range() {
        let mut worst = 0;
        for u in uniform(1_000_000, 1) {
            let x = -708.0 + 1417.0 * u;
            worst = worst.max(ulps(exp(x), x.exp()));
        }
        // Near zero, where the model's arguments mostly are.
        for u in uniform(1_000_000, 2) {
            let x = -5.0 + 10.0 * u;
            worst = worst.max(ulps(exp(x), x.exp()));
        }
        assert!(worst <= 1, "worst {worst} ulp");
    }

    #[test]
    fn exp_special_values_and_range_ends() {
        assert_eq!(exp(0.0), 1.0);
        assert!(ulps(exp(1.0), std::f64::consts::E) <= 1);
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert!(exp(f64::NAN).is_nan());
        assert_eq!(exp(709.8), f64::INFINITY);
        assert!(ulps(exp(709.7), 709.7f64.exp()) <= 1);
        assert_eq!(exp(-746.0), 0.0);
        // Subnormal results: within one unit of the smallest subnormal.
        for x in [-709.0, -720.0, -740.0, -745.0] {
            let (a, b) = (exp(x), x.exp());
            assert!(
                (a - b).abs() <= 5e-324 || ulps(a, b) <= 1,
                "{x}: {a:e} vs {b:e}"
            );
        }
    }

    #[test]
    fn ln_is_within_one_ulp_of_libm() {
        let mut worst = 0;
        // Log-uniform over the normal range.
        for u in uniform(1_000_000, 3) {
            let x = (-708.0 + 1417.0 * u).exp();
            worst = worst.max(ulps(ln(x), x.ln()));
        }
        // Near 1, where cancellation would show.
        for u in uniform(1_000_000, 4) {
            let x = 0.5 + 1.5 * u;
            worst = worst.max(ulps(ln(x), x.ln()));
        }
        assert!(worst <= 1, "worst {worst} ulp");
    }

    #[test]
    fn ln_special_values_and_subnormals() {
        assert_eq!(ln(1.0), 0.0);
        assert_eq!(ln(std::f64::consts::E), 1.0);
        assert_eq!(ln(0.0), f64::NEG_INFINITY);
        assert_eq!(ln(-0.0), f64::NEG_INFINITY);
        assert!(ln(-1.0).is_nan());
        assert!(ln(f64::NAN).is_nan());
        assert_eq!(ln(f64::INFINITY), f64::INFINITY);
        assert!(ulps(ln(f64::MAX), f64::MAX.ln()) <= 1);
        for x in [5e-324, 1e-310, 2.2e-308] {
            assert!(ulps(ln(x), x.ln()) <= 1, "{x:e}");
        }
    }

    #[test]
    fn exp_normal_and_ln_normal_give_the_bits_of_exp_and_ln_where_normal() {
        for u in uniform(1_000_000, 6) {
            let x = -708.0 + 1417.0 * u;
            assert_eq!(exp_normal(x).to_bits(), exp(x).to_bits(), "{x}");
            // Log-uniform over the positive normal doubles.
            let y = (-708.0 + 1417.0 * u).exp();
            assert_eq!(ln_normal(y).to_bits(), ln(y).to_bits(), "{y:e}");
        }
        for u in uniform(1_000_000, 7) {
            let x = -5.0 + 10.0 * u;
            assert_eq!(exp_normal(x).to_bits(), exp(x).to_bits(), "{x}");
            let y = 0.5 + 1.5 * u;
            assert_eq!(ln_normal(y).to_bits(), ln(y).to_bits(), "{y}");
        }
        for x in [-708.0, 0.0, 709.0] {
            assert_eq!(exp_normal(x).to_bits(), exp(x).to_bits(), "{x}");
        }
        for y in [f64::MIN_POSITIVE, 1.0, f64::MAX] {
            assert_eq!(ln_normal(y).to_bits(), ln(y).to_bits(), "{y:e}");
        }
        // Outside: the end values, and NaN, never garbage.
        assert_eq!(exp_normal(-1e4), exp(-708.0));
        assert_eq!(exp_normal(1e4), exp(709.0));
        assert!(exp_normal(f64::NAN).is_nan());
        for y in [0.0, -0.0, 1e-310, -1.0, f64::INFINITY, f64::NAN] {
            assert!(ln_normal(y).is_nan(), "{y:e}");
        }
    }

    #[test]
    fn powf_matches_libm_for_the_models_arguments() {
        // Eq. (50)'s pressure ratio power and Eq. (33)'s Reynolds number power.
        for u in uniform(100_000, 5) {
            let base = 0.5 + 0.52 * u;
            let (a, b) = (powf(base, 1.0 / 0.190_263), base.powf(1.0 / 0.190_263));
            assert!((a / b - 1.0).abs() < 4.0 * f64::EPSILON, "{base}");
            let re = 1e6 * (1.0 + 1e3 * u);
            let (a, b) = (powf(re, -0.14), re.powf(-0.14));
            assert!((a / b - 1.0).abs() < 8.0 * f64::EPSILON, "{re}");
        }
    }
}
