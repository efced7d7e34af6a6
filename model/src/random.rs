//! A small seeded pseudo-random generator (Marsaglia's xorshift64): reproducible
//! restarts and test targets without an RNG dependency. Not for cryptography.

/// Marsaglia's xorshift64 (shifts 13, 7, 17): period 2⁶⁴ − 1 over non-zero states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Xorshift64(u64);

impl Xorshift64 {
    /// The generator started at `seed` (a zero seed, a fixed point of xorshift, is replaced).
    pub fn new(seed: u64) -> Self {
        Xorshift64(if seed == 0 { 0x9E37_79B9_7F4A_7C15 } else { seed })
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.0 = x;
        x
    }

    /// Uniform in `[0, 1)`, from the top 53 bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_reproducible_and_in_range() {
        let (mut a, mut b) = (Xorshift64::new(7), Xorshift64::new(7));
        let mut sum = 0.0;
        for _ in 0..10_000 {
            let x = a.range(-2.0, 3.0);
            assert_eq!(x, b.range(-2.0, 3.0));
            assert!((-2.0..3.0).contains(&x));
            sum += x;
        }
        // the mean of U(-2, 3) is 0.5; its standard error over 10⁴ draws is 0.014
        assert!((sum / 10_000.0 - 0.5).abs() < 0.06, "mean {}", sum / 10_000.0);
        assert_ne!(Xorshift64::new(0).next_u64(), 0);
    }
}
