//! Reading a number from text as `str::parse::<f64>` does, faster for the plain
//! decimals that trajectory and batch files hold (`-12.5`, `35000`, `0.78`).
//!
//! A decimal of at most 15 significant digits is an integer below 2^53 divided by a
//! power of ten up to 10^22, both exact in an f64, so one correctly rounded division
//! gives the correctly rounded value, as `parse` does (Clinger's fast path). Any other
//! text (exponents, `inf`, white space, more digits) is left to `parse`.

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
    parse_plain_decimal_bytes(text.as_bytes())
}

/// [`parse_plain_decimal`] of bytes (a plain decimal is ASCII: no UTF-8 check needed).
#[inline]
pub fn parse_plain_decimal_bytes(text: &[u8]) -> Option<f64> {
    let (negative, body) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, text),
    };
    if body.len() > 20 {
        return None;
    }
    // The digits before the point, then those after it (if there is a point).
    let mut digits: u64 = 0;
    let mut i = 0;
    while let Some(&b) = body.get(i) {
        let d = b.wrapping_sub(b'0');
        if d >= 10 {
            break;
        }
        // 20 digits can wrap; such a text is refused below (at most 19).
        digits = digits.wrapping_mul(10).wrapping_add(u64::from(d));
        i += 1;
    }
    let mut after_point = 0;
    if let Some((&b, fraction)) = body[i..].split_first() {
        if b != b'.' {
            return None;
        }
        for &b in fraction {
            let d = b.wrapping_sub(b'0');
            if d >= 10 {
                return None;
            }
            digits = digits.wrapping_mul(10).wrapping_add(u64::from(d));
        }
        after_point = fraction.len();
    }
    let count = i + after_point;
    if count == 0 || count > 19 || digits > 1 << 53 {
        return None;
    }
    // Both operands are exact: the quotient is the decimal correctly rounded.
    let x = digits as f64 / EXACT_POWERS_OF_TEN[after_point];
    Some(if negative { -x } else { x })
}

/// A cell's number: `text` trimmed and read by `parse`, NaN when empty or unreadable
/// (the plain decimals through `parse_plain_decimal`, with the same bits).
#[inline]
pub fn parse_cell_or_nan(text: &str) -> f64 {
    match parse_plain_decimal(text) {
        Some(x) => x,
        // A plain decimal has no white space: only the other texts need the trim.
        None => text.trim().parse().unwrap_or(f64::NAN),
    }
}

/// [`parse_cell_or_nan`] of a cell's bytes; NaN too when they are not UTF-8.
#[inline]
pub fn parse_cell_bytes_or_nan(bytes: &[u8]) -> f64 {
    match parse_plain_decimal_bytes(bytes) {
        Some(x) => x,
        None => parse_other_cell(bytes),
    }
}

#[cold]
fn parse_other_cell(bytes: &[u8]) -> f64 {
    std::str::from_utf8(bytes).map_or(f64::NAN, parse_cell_or_nan)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let mut draws = crate::math::tests::uniform(usize::MAX, 11);
        let mut next = || (draws.next().unwrap() * (1u64 << 53) as f64) as u64;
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

    #[test]
    fn cells_read_as_trim_and_parse_read_them() {
        for text in [
            "",
            " ",
            "  12.5 ",
            "12.5",
            "\t-3\n",
            "1e3",
            " inf",
            "NaN",
            "x",
            "1.2.3",
            "\u{a0}7",
            "+.5",
            "-0",
            "0.30000000000000004",
        ] {
            let want = text.trim().parse::<f64>().unwrap_or(f64::NAN);
            assert_eq!(
                parse_cell_or_nan(text).to_bits(),
                want.to_bits(),
                "{text:?}"
            );
            assert_eq!(
                parse_cell_bytes_or_nan(text.as_bytes()).to_bits(),
                want.to_bits(),
                "{text:?}"
            );
        }
        // Bytes that are not UTF-8 read as missing.
        assert!(parse_cell_bytes_or_nan(b"1\xff").is_nan());
    }
}
