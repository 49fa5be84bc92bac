//! Numbers as text, faster than the standard library (`benches/README.md`) and with the
//! same results: writing an f64 as Rust's `{}` does.
//!
//! Writing: the shortest digits that read back as the same number (Żmij, the `zmij`
//! crate), laid out in plain decimal notation. Żmij and Rust's formatter agree on the
//! digits except when two shortest candidates are exactly equally near the number: Rust
//! takes the one above. That tie is detected exactly (integer arithmetic on the binary
//! significand) and decided as Rust does.
//!
//! Reading: `psmodel::decimal::parse_plain_decimal` (in the core, where the trajectory
//! reader uses it too).

/// Appends `x` (finite) as `format!("{x}")` would.
pub fn write_f64(out: &mut Vec<u8>, x: f64) {
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(x).as_bytes();
    match common_text(x, text) {
        Some(text) => out.extend_from_slice(text),
        None => write_f64_other(out, x, text),
    }
}

/// Rust's text of `x` in the common case, from Żmij's `text`: Żmij wrote plain notation
/// and no tie is possible, so Rust's text is the same but for a trailing ".0". Żmij
/// writes plain notation when the leading digit's power of ten is -5 to 15, which
/// 1e-4 <= |x| < 1e15 guarantees without looking for an 'e' (the shortest digits of
/// such an x round to at most 10^15). `None` otherwise (`write_f64_other` decides).
#[inline(always)]
fn common_text(x: f64, text: &[u8]) -> Option<&[u8]> {
    let abs = x.abs();
    if (1e-4..1e15).contains(&abs) && !tie_possible(x) {
        Some(match text {
            [head @ .., b'.', b'0'] => head,
            _ => text,
        })
    } else {
        None
    }
}

/// Bytes of a line gathered on the stack and appended to a `Vec` in one copy: each
/// number's text is moved by two fixed-size copies (that may overlap) instead of a
/// `memcpy` call of its length, and the `Vec`'s capacity is checked once per line.
pub struct LineBuffer {
    bytes: [u8; LINE_BUFFER_BYTES],
    len: usize,
}

const LINE_BUFFER_BYTES: usize = 256;

/// The longest piece a `LineBuffer` takes in its array: more than the longest text of
/// an f64 (24 bytes) and a short input line.
const PIECE_BYTES: usize = 64;

impl Default for LineBuffer {
    fn default() -> Self {
        LineBuffer {
            bytes: [0; LINE_BUFFER_BYTES],
            len: 0,
        }
    }
}

impl LineBuffer {
    /// Appends what was gathered to `out` and starts again.
    #[inline]
    pub fn flush(&mut self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.bytes[..self.len]);
        self.len = 0;
    }

    /// Flushes to `out` unless a piece fits.
    #[inline(always)]
    fn make_room(&mut self, out: &mut Vec<u8>) {
        if self.len + PIECE_BYTES > LINE_BUFFER_BYTES {
            self.flush(out);
        }
    }

    #[inline(always)]
    pub fn push(&mut self, out: &mut Vec<u8>, byte: u8) {
        self.make_room(out);
        self.bytes[self.len] = byte;
        self.len += 1;
    }

    /// Appends `text` (gathered if it is at most `PIECE_BYTES`, else straight to `out`).
    #[inline(always)]
    pub fn push_bytes(&mut self, out: &mut Vec<u8>, text: &[u8]) {
        self.make_room(out);
        let (at, n) = (self.len, text.len());
        let bytes = &mut self.bytes;
        match n {
            32..=PIECE_BYTES => {
                bytes[at..at + 32].copy_from_slice(&text[..32]);
                bytes[at + n - 32..at + n].copy_from_slice(&text[n - 32..]);
            }
            16..=31 => {
                bytes[at..at + 16].copy_from_slice(&text[..16]);
                bytes[at + n - 16..at + n].copy_from_slice(&text[n - 16..]);
            }
            8..=15 => {
                bytes[at..at + 8].copy_from_slice(&text[..8]);
                bytes[at + n - 8..at + n].copy_from_slice(&text[n - 8..]);
            }
            4..=7 => {
                bytes[at..at + 4].copy_from_slice(&text[..4]);
                bytes[at + n - 4..at + n].copy_from_slice(&text[n - 4..]);
            }
            0..=3 => {
                for (k, &b) in text.iter().enumerate() {
                    bytes[at + k] = b;
                }
            }
            _ => {
                self.flush(out);
                out.extend_from_slice(text);
                return;
            }
        }
        self.len += n;
    }

    /// Appends `x` (finite) as `write_f64` does.
    #[inline(always)]
    pub fn push_f64(&mut self, out: &mut Vec<u8>, x: f64) {
        let mut buffer = zmij::Buffer::new();
        let text = buffer.format_finite(x).as_bytes();
        match common_text(x, text) {
            Some(text) => self.push_bytes(out, text),
            None => {
                self.flush(out);
                write_f64_other(out, x, text);
            }
        }
    }
}

/// `write_f64` where Żmij may have written an exponent or a tie is possible: `text` is
/// Żmij's.
#[cold]
#[inline(never)]
fn write_f64_other(out: &mut Vec<u8>, x: f64, text: &[u8]) {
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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// `x` by `write_f64`, checked against `LineBuffer::push_f64` (alone and after
    /// other pieces, so that the buffer also flushes).
    fn shown(x: f64) -> String {
        let mut out = Vec::new();
        write_f64(&mut out, x);
        for before in [0, 7, 230] {
            let (mut line, mut gathered) = (LineBuffer::default(), Vec::new());
            for _ in 0..before {
                line.push(&mut gathered, b',');
            }
            line.push_f64(&mut gathered, x);
            line.flush(&mut gathered);
            assert_eq!(&gathered[..before], &b",".repeat(before)[..], "{x:e}");
            assert_eq!(gathered[before..], out[..], "{x:e}");
        }
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn a_line_buffer_gathers_pieces_of_any_length_in_order() {
        let mut next = bits(5);
        let (mut line, mut gathered, mut want) = (LineBuffer::default(), Vec::new(), Vec::new());
        for _ in 0..10_000 {
            let n = (next() % 70) as usize;
            let piece: Vec<u8> = (0..n).map(|_| next() as u8).collect();
            line.push_bytes(&mut gathered, &piece);
            want.extend_from_slice(&piece);
        }
        line.flush(&mut gathered);
        assert_eq!(gathered, want);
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
}
