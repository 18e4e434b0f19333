//! A small deterministic pseudo-random generator (SplitMix64) and counter-based hashing.
//!
//! The scanner draws its noise from a hash of `(seed, station, row, column)` rather than
//! from a shared sequential stream, so the cloud is bit-identical whatever the number of
//! threads and whatever order rayon runs the rows in.

/// One SplitMix64 output step: a bijective 64-bit mix with good avalanche.
#[inline]
pub(crate) fn mix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Hash of a seed and three counters.
#[inline]
pub(crate) fn key(seed: u64, a: u64, b: u64, c: u64) -> u64 {
    mix64(mix64(mix64(seed ^ 0x5CA7_5EED) ^ a) ^ b.rotate_left(21)) ^ mix64(c)
}

/// A uniform value in `[0, 1)` from the top 53 bits.
#[inline]
pub(crate) fn unit_f64(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal value (Box–Muller, one of the pair) from 64 random bits.
#[inline]
pub(crate) fn std_normal(bits: u64) -> f64 {
    // u1 in (0, 1]: never zero, so the logarithm is finite.
    let u1 = ((bits >> 32) as f64 + 1.0) * (1.0 / 4_294_967_296.0);
    let u2 = (bits & 0xFFFF_FFFF) as f64 * (1.0 / 4_294_967_296.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A sequential SplitMix64 generator (used by the tests for random scenes).
#[cfg(test)]
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64 {
    state: u64,
}

#[cfg(test)]
impl SplitMix64 {
    /// A generator started from `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform value in `[0, 1)`.
    pub(crate) fn next_f64(&mut self) -> f64 {
        unit_f64(self.next_u64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // First outputs of SplitMix64 seeded with 1234567 (reference implementation).
        let mut g = SplitMix64::new(1234567);
        assert_eq!(g.next_u64(), 6457827717110365317);
        assert_eq!(g.next_u64(), 3203168211198807973);
    }

    #[test]
    fn uniform_and_normal_are_sane() {
        let mut g = SplitMix64::new(7);
        let n = 20_000;
        let (mut s, mut s2, mut u_sum) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let u = g.next_f64();
            assert!((0.0..1.0).contains(&u));
            u_sum += u;
            let z = std_normal(g.next_u64());
            assert!(z.is_finite());
            s += z;
            s2 += z * z;
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "var {var}");
        assert!((u_sum / n as f64 - 0.5).abs() < 0.01);
        // Extreme bit patterns stay finite.
        assert!(std_normal(0).is_finite());
        assert!(std_normal(u64::MAX).is_finite());
    }

    #[test]
    fn key_depends_on_every_counter() {
        let k = key(1, 2, 3, 4);
        assert_ne!(k, key(0, 2, 3, 4));
        assert_ne!(k, key(1, 0, 3, 4));
        assert_ne!(k, key(1, 2, 0, 4));
        assert_ne!(k, key(1, 2, 3, 0));
        assert_eq!(k, key(1, 2, 3, 4));
    }
}
