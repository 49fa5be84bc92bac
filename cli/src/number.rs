//! Numbers as text, faster than the standard library (`benches/README.md`) and with the
//! same results: writing an f64 as Rust's `{}` does, reading a plain decimal as `parse` does.
//!
//! Writing: the shortest digits that read back as the same number (Żmij, the `zmij`
//! crate), laid out in plain decimal notation. Żmij and Rust's formatter agree on the
//! digits except when two shortest candidates are exactly equally near the number: Rust
//! takes the one above. That tie is detected exactly (integer arithmetic on the binary
//! significand) and decided as Rust does.
//!
//! Reading: a decimal of at most 15 significant digits is an integer below 2^53 divided
//! by a power of ten up to 10^22, both exact in an f64, so one correctly rounded
//! division gives the correctly rounded value, as `parse` does (Clinger's fast path).

/// Appends `x` (finite) as `format!("{x}")` would.
pub fn write_f64(out: &mut Vec<u8>, x: f64) {
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(x).as_bytes();
    // The common case: Żmij wrote plain notation and no tie is possible; Rust's text is
    // the same but for a trailing ".0". Żmij writes plain notation when the leading
    // digit's power of ten is -5 to 15, which 1e-4 <= |x| < 1e15 guarantees without
    // looking for an 'e' (the shortest digits of such an x round to at most 10^15).
    let abs = x.abs();
    if (1e-4..1e15).contains(&abs) && !tie_possible(x) {
        let text = match text {
            [head @ .., b'.', b'0'] => head,
            _ => text,
        };
        out.extend_from_slice(text);
        return;
    }
    if !tie_possible(x) && !text.contains(&b'e') {
        out.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text));
        return;
    }
    // Żmij writes [-]digits[.digits][e(+|-)exponent]: read the digits as an integer and
    // the power of ten of the last one.
    let (negative, text) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    let (mantissa, exponent) = match text.iter().position(|&b| b == b'e') {
        Some(e) => (&text[..e], parse_exponent(&text[e + 1..])),
        None => (text, 0),
    };
    let mut digits: u64 = 0;
    let mut after_point: Option<i32> = None;
    for &b in mantissa {
        if b == b'.' {
            after_point = Some(0);
        } else {
            digits = digits * 10 + u64::from(b - b'0');
            if let Some(n) = after_point.as_mut() {
                *n += 1;
            }
        }
    }
    let mut power = exponent - after_point.unwrap_or(0);
    if negative {
        out.push(b'-');
    }
    if digits == 0 {
        out.push(b'0');
        return;
    }
    if is_tie_above(x.abs(), digits, power) {
        digits += 1;
    }
    while digits.is_multiple_of(10) {
        digits /= 10;
        power += 1;
    }
    let mut text = [0u8; 20];
    let mut n = text.len();
    let mut d = digits;
    while d > 0 {
        n -= 1;
        text[n] = b'0' + (d % 10) as u8;
        d /= 10;
    }
    let digits = &text[n..];
    // The decimal point after `point` digits.
    let point = digits.len() as i32 + power;
    if point <= 0 {
        out.extend_from_slice(b"0.");
        out.extend(std::iter::repeat_n(b'0', (-point) as usize));
        out.extend_from_slice(digits);
    } else if point as usize >= digits.len() {
        out.extend_from_slice(digits);
        out.extend(std::iter::repeat_n(b'0', point as usize - digits.len()));
    } else {
        out.extend_from_slice(&digits[..point as usize]);
        out.push(b'.');
        out.extend_from_slice(&digits[point as usize..]);
    }
}

/// Whether `x` could be a tie between two shortest candidates: only when it has few
/// significant bits. A tie x = (D + ½)·10^p with D < 10^17 has x = odd·2^(p − 1) and
/// p > log10 |x| − 17, so the lowest set bit of x must be high enough.
#[inline]
fn tie_possible(x: f64) -> bool {
    let bits = x.to_bits();
    let field = ((bits >> 52) & 0x7ff) as i32;
    if field == 0 {
        return true; // zero or subnormal: the exact test decides
    }
    let significand = (bits & ((1 << 52) - 1)) | (1 << 52);
    let twos = field - 1075 + significand.trailing_zeros() as i32;
    // log10 |x| >= (field − 1023) log10 2; half a unit of margin for the rounding.
    f64::from(twos + 1) > f64::from(field - 1023) * std::f64::consts::LOG10_2 - 17.5
}

/// Whether `x` (finite, > 0) is exactly `(digits + ½)·10^power`.
fn is_tie_above(x: f64, digits: u64, power: i32) -> bool {
    let bits = x.to_bits();
    let field = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (significand, binary_exponent) = if field == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), field - 1075)
    };
    // x = odd · 2^twos; (2 digits + 1)/2 · 10^power = (2 digits + 1) · 5^power ·
    // 2^(power − 1), with 2 digits + 1 odd: equal only if the powers of two match.
    let twos = binary_exponent + significand.trailing_zeros() as i32;
    let odd = u128::from(significand >> significand.trailing_zeros());
    if twos != power - 1 {
        return false;
    }
    let candidate = 2 * u128::from(digits) + 1;
    let five = |n: i32| 5u128.checked_pow(n as u32);
    if power >= 0 {
        five(power).and_then(|p| candidate.checked_mul(p)) == Some(odd)
    } else {
        five(-power).and_then(|p| odd.checked_mul(p)) == Some(candidate)
    }
}

fn parse_exponent(text: &[u8]) -> i32 {
    let (sign, digits) = match text.split_first() {
        Some((b'-', rest)) => (-1, rest),
        Some((b'+', rest)) => (1, rest),
        _ => (1, text),
    };
    sign * digits
        .iter()
        .fold(0i32, |acc, &d| acc * 10 + i32::from(d - b'0'))
}

/// The powers of ten exact in an f64.
const EXACT_POWERS_OF_TEN: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// `text.parse::<f64>()` when `text` is a plain decimal (`[+-]digits[.digits]`, at
/// most 19 digits) whose digits make an integer up to 2^53; `None` for any other text
/// (then `parse` decides).
#[inline]
pub fn parse_plain_decimal(text: &str) -> Option<f64> {
    let text = text.as_bytes();
    let (negative, body) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, text),
    };
    if body.len() > 20 {
        return None;
    }
    let mut digits: u64 = 0;
    let mut point = None;
    for (i, &b) in body.iter().enumerate() {
        match b {
            // 20 digits can wrap; such a text is refused below (at most 19).
            b'0'..=b'9' => digits = digits.wrapping_mul(10).wrapping_add(u64::from(b - b'0')),
            b'.' if point.is_none() => point = Some(i),
            _ => return None,
        }
    }
    let count = body.len() - usize::from(point.is_some());
    if count == 0 || count > 19 || digits > 1 << 53 {
        return None;
    }
    let after_point = point.map_or(0, |p| body.len() - p - 1);
    // Both operands are exact: the quotient is the decimal correctly rounded.
    let x = digits as f64 / EXACT_POWERS_OF_TEN[after_point];
    Some(if negative { -x } else { x })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn shown(x: f64) -> String {
        let mut out = Vec::new();
        write_f64(&mut out, x);
        String::from_utf8(out).unwrap()
    }

    #[test]
    // The ties are written as their exact values, which take more than 17 digits.
    #[allow(clippy::excessive_precision)]
    fn the_same_text_as_display_for_chosen_values() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            10.0,
            100.0,
            123.456,
            0.1 + 0.2,
            1e-7,
            1.5e-300,
            5e-324,
            1e21,
            1e22,
            1.7976931348623157e308,
            f64::MIN_POSITIVE,
            65_000.0,
            0.000_123,
            9_007_199_254_740_993.0,
            123_456_789_012_345_680.0,
            // Ties between two shortest candidates (found in batch output).
            1_969_731_282_666_582.25,
            76_141_675_766_508.625,
            -76_141_675_766_508.625,
        ] {
            assert_eq!(shown(x), format!("{x}"), "{x:e}");
        }
    }

    /// The digits of a number's text without sign, point, leading or trailing zeros.
    fn significant_digits(text: &str) -> String {
        let digits: String = text.chars().filter(char::is_ascii_digit).collect();
        digits.trim_matches('0').to_string()
    }

    /// xorshift64*, for repeatable pseudo-random bits (the CLI's tests share it).
    pub(crate) fn bits(seed: u64) -> impl FnMut() -> u64 {
        let mut s = seed;
        move || {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            s.wrapping_mul(0x2545_f491_4f6c_dd1d)
        }
    }

    #[test]
    fn the_same_text_as_display_for_many_random_doubles() {
        // Random bit patterns (every exponent) and random values of the magnitudes a
        // batch writes.
        let mut next = bits(0x9e37_79b9_7f4a_7c15);
        for i in 0..1_000_000 {
            let b = next();
            let x = if i % 2 == 0 {
                f64::from_bits(b)
            } else {
                (b >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi((i % 19) - 9)
            };
            if x.is_finite() {
                assert_eq!(shown(x), format!("{x}"), "{x:e} ({b:#x})");
            }
        }
    }

    #[test]
    fn the_same_text_as_display_at_the_edges_of_the_plain_notation_test() {
        // Every double within a few thousand ulps of 1e-5, 1e-4, 1e15 and 1e16 (the
        // edges of Żmij's plain notation and of the test that skips looking for it).
        for edge in [1e-5f64, 1e-4, 1e15, 1e16] {
            for sign in [1.0, -1.0] {
                let bits = (sign * edge).to_bits();
                for d in 0..4000u64 {
                    for x in [f64::from_bits(bits + d), f64::from_bits(bits - d)] {
                        assert_eq!(shown(x), format!("{x}"), "{x:e}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_same_text_as_display_where_ties_are_likely() {
        // Numbers with few fractional bits near 2^47..2^57, where the 16th or 17th
        // digit is often exactly halfway.
        let mut next = bits(42);
        let mut ties = 0;
        for i in 0..300_000 {
            let scale = 2f64.powi(47 + (i % 11));
            let x = ((next() >> 11) as f64 / (1u64 << 53) as f64 + 1.0) * scale;
            let x = (x * 8.0).round() / 8.0;
            let mut zmij_only = zmij::Buffer::new();
            let zmij_digits =
                significant_digits(zmij_only.format_finite(x).split('e').next().unwrap());
            ties += usize::from(zmij_digits != significant_digits(&format!("{x}")));
            assert_eq!(shown(x), format!("{x}"), "{x:e}");
        }
        // The grid reaches the ties, where Żmij's digits alone would differ.
        assert!(ties > 100, "{ties}");
    }

    #[test]
    fn plain_decimals_read_as_parse_reads_them() {
        for text in [
            "0",
            "-0",
            "+0",
            "0.0",
            "55000.0",
            "0.7000799999999999",
            "300.08",
            "5.",
            ".5",
            "-.5",
            "+7",
            "007",
            "9007199254740992",
            "9007199254740993",
            "0.1",
            "0.30000000000000004",
            "1234567890123456789",
            "12345678901234567890",
            "0.0000000000000000001",
            ".",
            "-",
            "+",
            "",
            "1.2.3",
            "1e5",
            "inf",
            "NaN",
            "--1",
            "1-",
            " 1",
            "1_0",
        ] {
            let want = text.parse::<f64>().ok();
            match parse_plain_decimal(text) {
                Some(x) => assert_eq!(Some(x.to_bits()), want.map(f64::to_bits), "{text}"),
                None => assert!(
                    want.is_none() || text.len() > 15 || text.contains(['e', 'i', 'N']),
                    "{text}: not read"
                ),
            }
        }
        // Random decimals of 1 to 20 digits with the point anywhere, signs, zeros.
        let mut next = bits(11);
        let mut read = 0;
        for _ in 0..1_000_000 {
            let b = next();
            let digits = 1 + (b % 20) as usize;
            let mut text = String::new();
            match (b >> 8) % 4 {
                0 => text.push('-'),
                1 => text.push('+'),
                _ => {}
            }
            let point = ((b >> 16) % (digits as u64 + 2)) as usize;
            let mut d = next();
            for i in 0..digits {
                if i == point {
                    text.push('.');
                }
                text.push(char::from(b'0' + (d % 10) as u8));
                d /= 10;
                if d == 0 {
                    d = next();
                }
            }
            let want = text.parse::<f64>().unwrap();
            if let Some(x) = parse_plain_decimal(&text) {
                assert_eq!(x.to_bits(), want.to_bits(), "{text}");
                read += 1;
            }
        }
        // Most are read (those of at most 15 digits always).
        assert!(read > 700_000, "{read}");
    }
}
