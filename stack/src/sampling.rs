use msgs::SplitMix64;

/// Fills the exploration noise of one rollout. Implementations must depend only on
/// (seed, iteration, rollout), so results never depend on how rollouts are spread over threads.
pub trait Sampler: Sync {
    /// Writes `2 * horizon` values (steering, throttle interleaved) for `rollout` of `iteration`.
    fn fill(&self, seed: u64, iteration: u64, rollout: usize, out: &mut [f32]);
}

/// Gaussian exploration noise per channel: independent per step (white, as AutoRally) or a
/// stationary first-order process whose step-to-step correlation is `correlation`, so that a
/// rollout explores a held manoeuvre (a committed turn-in, a throttle held open) rather than
/// jitter the car's servo and tyres filter away.
#[derive(Debug, Clone)]
pub struct GaussianSampler {
    /// Standard deviation of the steering noise.
    pub steering_std: f32,
    /// Standard deviation of the throttle noise.
    pub throttle_std: f32,
    /// Step-to-step correlation of the noise, exp(-dt / tau), in [0, 1) (0: white).
    pub correlation: f32,
}

impl GaussianSampler {
    /// The sampler a controller's settings ask for: their stds, and the step-to-step
    /// correlation exp(-dt / tau) of their noise correlation time tau (white when tau is 0).
    pub fn for_config(config: &crate::MppiConfig) -> Self {
        GaussianSampler {
            steering_std: config.steering_std,
            throttle_std: config.throttle_std,
            correlation: if config.noise_correlation_s > 0.0 {
                (-config.dt / config.noise_correlation_s).exp()
            } else {
                0.0
            },
        }
    }
}

impl Sampler for GaussianSampler {
    fn fill(&self, seed: u64, iteration: u64, rollout: usize, out: &mut [f32]) {
        let key = SplitMix64::mix(seed ^ SplitMix64::mix(iteration.wrapping_add(1)))
            ^ SplitMix64::mix(
                (rollout as u64)
                    .wrapping_mul(0x9e37_79b9_7f4a_7c15)
                    .wrapping_add(7),
            );
        let mut g = SplitMix64::new(key);
        if self.correlation == 0.0 {
            for pair in out.chunks_exact_mut(2) {
                pair[0] = irwin_hall_normal(g.next_u64()) * self.steering_std;
                pair[1] = irwin_hall_normal(g.next_u64()) * self.throttle_std;
            }
            return;
        }
        // A stationary first-order process: each step keeps `a` of the last and adds fresh noise
        // scaled so the spread stays the requested one.
        let a = self.correlation;
        debug_assert!((0.0..1.0).contains(&a), "correlation {a} outside [0, 1)");
        let b = (1.0 - a * a).sqrt();
        let (mut s, mut t) = (
            irwin_hall_normal(g.next_u64()),
            irwin_hall_normal(g.next_u64()),
        );
        for pair in out.chunks_exact_mut(2) {
            pair[0] = s * self.steering_std;
            pair[1] = t * self.throttle_std;
            s = a * s + b * irwin_hall_normal(g.next_u64());
            t = a * t + b * irwin_hall_normal(g.next_u64());
        }
    }
}

/// A standard normal number from 64 random bits: the sum of four 16-bit uniforms, centred and
/// scaled to unit variance (Irwin-Hall). Tails stop at +-3.46 sigma, which exploration noise
/// does not miss, and it costs one generator call instead of a logarithm and a cosine.
#[inline(always)]
pub(crate) fn irwin_hall_normal(bits: u64) -> f32 {
    let sum = (bits & 0xffff) + ((bits >> 16) & 0xffff) + ((bits >> 32) & 0xffff) + (bits >> 48);
    // Each uniform is (k + 0.5) / 65536; four of them have mean 2 and variance 1/3.
    let u = (sum as f32 + 2.0) * (1.0 / 65536.0);
    (u - 2.0) * 1.732_050_8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_has_the_requested_spread_and_depends_only_on_its_key() {
        let s = GaussianSampler {
            steering_std: 0.3,
            throttle_std: 0.5,
            correlation: 0.0,
        };
        let mut a = vec![0.0f32; 20000];
        s.fill(3, 4, 5, &mut a);
        let mut b = vec![0.0f32; 20000];
        s.fill(3, 4, 5, &mut b);
        assert_eq!(a, b);
        let var = |v: Vec<f32>| v.iter().map(|x| (x * x) as f64).sum::<f64>() / v.len() as f64;
        let steer: Vec<f32> = a.iter().step_by(2).cloned().collect();
        let thr: Vec<f32> = a.iter().skip(1).step_by(2).cloned().collect();
        assert!((var(steer).sqrt() - 0.3).abs() < 0.01);
        assert!((var(thr).sqrt() - 0.5).abs() < 0.015);
        s.fill(3, 4, 6, &mut b);
        assert_ne!(a, b, "another rollout draws other numbers");
    }

    #[test]
    fn correlated_noise_keeps_the_spread_and_has_the_asked_correlation() {
        let s = GaussianSampler {
            steering_std: 0.3,
            throttle_std: 0.5,
            correlation: 0.8,
        };
        // Many short rollouts, as MPPI draws them: the first step must already have the spread.
        let (mut first, mut all, mut lag) = (Vec::new(), Vec::new(), Vec::new());
        let (mut thr_all, mut thr_lag) = (Vec::new(), Vec::new());
        for rollout in 0..400 {
            let mut a = vec![0.0f32; 200];
            s.fill(3, 4, rollout, &mut a);
            let steer: Vec<f64> = a.iter().step_by(2).map(|&x| x as f64 / 0.3).collect();
            let thr: Vec<f64> = a
                .iter()
                .skip(1)
                .step_by(2)
                .map(|&x| x as f64 / 0.5)
                .collect();
            first.push(steer[0]);
            lag.extend(steer.windows(2).map(|w| w[0] * w[1]));
            all.extend(steer);
            thr_lag.extend(thr.windows(2).map(|w| w[0] * w[1]));
            thr_all.extend(thr);
        }
        let mean_sq = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        assert!(
            (mean_sq(&all).sqrt() - 1.0).abs() < 0.05,
            "{}",
            mean_sq(&all)
        );
        assert!(
            (mean_sq(&first).sqrt() - 1.0).abs() < 0.1,
            "{}",
            mean_sq(&first)
        );
        assert!(
            (mean(&lag) - 0.8).abs() < 0.05,
            "lag-1 correlation {}",
            mean(&lag)
        );
        let white = GaussianSampler {
            correlation: 0.0,
            ..s.clone()
        };
        let mut w = vec![0.0f32; 20000];
        white.fill(3, 4, 5, &mut w);
        let ws: Vec<f64> = w.iter().step_by(2).map(|&x| x as f64 / 0.3).collect();
        let wl: Vec<f64> = ws.windows(2).map(|p| p[0] * p[1]).collect();
        assert!(
            mean(&wl).abs() < 0.05,
            "white noise correlated {}",
            mean(&wl)
        );
    }
}
