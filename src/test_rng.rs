//! A small deterministic random source for the tests (xorshift64): the same inputs on
//! every run and machine, without a dependency.

/// Uniform numbers in [0, 1) from `seed` (non-zero), 53 random bits each.
pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut x = seed;
    move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}
