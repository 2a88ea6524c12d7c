use msgs::SplitMix64;

/// Fills the exploration noise of one rollout. Implementations must depend only on
/// (seed, iteration, rollout), so results never depend on how rollouts are spread over threads.
pub trait Sampler: Sync {
    /// Writes `2 * horizon` values (steering, throttle interleaved) for `rollout` of `iteration`.
    fn fill(&self, seed: u64, iteration: u64, rollout: usize, out: &mut [f32]);
}

/// Independent Gaussian noise per step and channel.
#[derive(Debug, Clone)]
pub struct GaussianSampler {
    /// Standard deviation of the steering noise.
    pub steering_std: f32,
    /// Standard deviation of the throttle noise.
    pub throttle_std: f32,
}

impl Sampler for GaussianSampler {
    fn fill(&self, seed: u64, iteration: u64, rollout: usize, out: &mut [f32]) {
        let key = SplitMix64::mix(seed ^ SplitMix64::mix(iteration.wrapping_add(1)))
            ^ SplitMix64::mix((rollout as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15).wrapping_add(7));
        let mut g = SplitMix64::new(key);
        for pair in out.chunks_exact_mut(2) {
            // Box-Muller gives two normals per two uniforms: one for each channel.
            let u1 = 1.0 - g.next_f64();
            let u2 = g.next_f64();
            let r = (-2.0 * u1.ln()).sqrt();
            let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
            pair[0] = (r * c) as f32 * self.steering_std;
            pair[1] = (r * s) as f32 * self.throttle_std;
        }
    }
}
