/// Derives the seed of a named random stream from a run's seed.
///
/// Every random stream of a run (sensor noise, the controller's sampling, faults) is keyed by a
/// name, so adding a stream never shifts the numbers another stream draws.
pub fn derive_seed(run_seed: u64, name: &str) -> u64 {
    // FNV-1a over the name, then mixed with the run seed through SplitMix64's finaliser.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    SplitMix64::mix(h ^ SplitMix64::mix(run_seed))
}

/// A tiny counter-based generator: the n-th number of a stream depends only on (seed, n), so
/// parallel workers keyed by index draw the same numbers for any thread count.
#[derive(Debug, Clone, Copy)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator starting at `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// SplitMix64's output finaliser: a bijective 64-bit mix.
    #[inline]
    pub fn mix(mut z: u64) -> u64 {
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        Self::mix(self.state)
    }

    /// A uniform number in [0, 1).
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal number (Box-Muller, one of the pair).
    #[inline]
    pub fn next_normal(&mut self) -> f64 {
        let u1 = 1.0 - self.next_f64();
        let u2 = self.next_f64();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_seeds_differ_by_name_and_seed() {
        assert_ne!(derive_seed(1, "mppi"), derive_seed(1, "imu"));
        assert_ne!(derive_seed(1, "mppi"), derive_seed(2, "mppi"));
        assert_eq!(derive_seed(7, "imu"), derive_seed(7, "imu"));
    }

    #[test]
    fn normals_have_unit_variance() {
        let mut g = SplitMix64::new(42);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| g.next_normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "var {var}");
    }
}
