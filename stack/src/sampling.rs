use crate::LANES;
use msgs::SplitMix64;

/// Draws the exploration noise of rollouts. Implementations must depend only on
/// (seed, iteration, rollout), so results never depend on how rollouts are spread over threads.
pub trait Sampler: Sync {
    /// Writes `2 * horizon` values (steering, throttle interleaved) for `rollout` of `iteration`.
    fn fill(&self, seed: u64, iteration: u64, rollout: usize, out: &mut [f32]);

    /// Writes the noise of rollouts `first..first + LANES` in the layout the rollout kernel and
    /// the weighted mean read: step by step, the steering values of every lane, then their
    /// throttle values (`out[(2 * t + channel) * LANES + lane]`). Must equal [`Sampler::fill`]
    /// lane by lane, bit for bit.
    fn fill_lanes(&self, seed: u64, iteration: u64, first: usize, out: &mut [f32]) {
        let h = out.len() / (2 * LANES);
        let mut one = vec![0.0f32; 2 * h];
        for lane in 0..LANES {
            self.fill(seed, iteration, first + lane, &mut one);
            for (t, pair) in one.chunks_exact(2).enumerate() {
                out[2 * t * LANES + lane] = pair[0];
                out[(2 * t + 1) * LANES + lane] = pair[1];
            }
        }
    }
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

impl GaussianSampler {
    /// The key of one rollout's stream: a counter-based generator, so that any draw is a pure
    /// function of (seed, iteration, rollout, step, channel).
    #[inline(always)]
    fn rollout_key(seed: u64, iteration: u64, rollout: usize) -> u64 {
        SplitMix64::mix(seed ^ SplitMix64::mix(iteration.wrapping_add(1)))
            ^ SplitMix64::mix(
                (rollout as u64)
                    .wrapping_mul(0x9e37_79b9_7f4a_7c15)
                    .wrapping_add(7),
            )
    }

    /// The standard normal draw of step `t`, channel `c` (0 steering, 1 throttle) of the stream
    /// `key`: two rounds of a 32-bit integer hash (vectorises on any x86-64 vector unit), then
    /// Irwin-Hall of its four bytes.
    #[inline(always)]
    fn draw(key: u64, t: usize, c: usize) -> f32 {
        irwin_hall_normal32(keyed_hash32(key, (2 * t + c) as u32))
    }
}

impl Sampler for GaussianSampler {
    fn fill(&self, seed: u64, iteration: u64, rollout: usize, out: &mut [f32]) {
        let key = Self::rollout_key(seed, iteration, rollout);
        // A stationary first-order process: each step keeps `a` of the last and adds fresh noise
        // scaled so the spread stays the requested one (a = 0: white noise, b = 1).
        let a = self.correlation;
        debug_assert!((0.0..1.0).contains(&a), "correlation {a} outside [0, 1)");
        let b = (1.0 - a * a).sqrt();
        let (mut s, mut th) = (Self::draw(key, 0, 0), Self::draw(key, 0, 1));
        for (t, pair) in out.chunks_exact_mut(2).enumerate() {
            if t > 0 {
                s = a * s + b * Self::draw(key, t, 0);
                th = a * th + b * Self::draw(key, t, 1);
            }
            pair[0] = s * self.steering_std;
            pair[1] = th * self.throttle_std;
        }
    }

    #[inline(always)]
    fn fill_lanes(&self, seed: u64, iteration: u64, first: usize, out: &mut [f32]) {
        let keys: [u64; LANES] =
            std::array::from_fn(|l| Self::rollout_key(seed, iteration, first + l));
        // The keys split once (the same numbers as `draw`).
        let lo: [u32; LANES] = keys.map(|k| k as u32);
        let hi: [u32; LANES] = keys.map(|k| (k >> 32) as u32);
        let draw = |l: usize, counter: u32| {
            irwin_hall_normal32(keyed_hash32_halves(lo[l], hi[l], counter))
        };
        let a = self.correlation;
        let b = (1.0 - a * a).sqrt();
        let (sd_s, sd_t) = (self.steering_std, self.throttle_std);
        let mut s: [f32; LANES] = std::array::from_fn(|l| draw(l, 0));
        let mut th: [f32; LANES] = std::array::from_fn(|l| draw(l, 1));
        for (t, step) in out.chunks_exact_mut(2 * LANES).enumerate() {
            let (steer, throttle) = step.split_at_mut(LANES);
            if t > 0 {
                let (cs, ct) = ((2 * t) as u32, (2 * t + 1) as u32);
                for l in 0..LANES {
                    s[l] = a * s[l] + b * draw(l, cs);
                    th[l] = a * th[l] + b * draw(l, ct);
                }
            }
            for l in 0..LANES {
                steer[l] = s[l] * sd_s;
                throttle[l] = th[l] * sd_t;
            }
        }
    }
}

/// Two rounds of [`hash32`]: the bits of `counter` in the stream `key`.
#[inline(always)]
pub(crate) fn keyed_hash32(key: u64, counter: u32) -> u32 {
    keyed_hash32_halves(key as u32, (key >> 32) as u32, counter)
}

/// [`keyed_hash32`] with the key's low and high halves apart: lanes that hash many counters
/// of one key split it once, and their hashing is then 32-bit alone (twice as many lanes to a
/// vector register as with the 64-bit key).
#[inline(always)]
pub(crate) fn keyed_hash32_halves(lo: u32, hi: u32, counter: u32) -> u32 {
    hash32(lo.wrapping_add(hash32(counter ^ hi)))
}

/// A 32-bit integer hash with full avalanche (Wellons' lowbias32).
#[inline(always)]
pub(crate) fn hash32(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

/// A standard normal number from 32 random bits: the sum of its four bytes as uniforms, centred
/// and scaled to unit variance (Irwin-Hall). Tails stop at +-3.46 sigma and values fall on a
/// grid of 0.007 sigma, neither of which exploration noise notices.
#[inline(always)]
pub(crate) fn irwin_hall_normal32(bits: u32) -> f32 {
    let sum = (bits & 0xff) + ((bits >> 8) & 0xff) + ((bits >> 16) & 0xff) + (bits >> 24);
    // Each uniform is (k + 0.5) / 256; four of them have mean 2 and variance about 1/3.
    let u = (sum as f32 + 2.0) * (1.0 / 256.0);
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
    fn the_lane_layout_holds_the_same_draws_bit_for_bit() {
        for correlation in [0.0, 0.8] {
            let s = GaussianSampler {
                steering_std: 0.3,
                throttle_std: 0.5,
                correlation,
            };
            let h = 37;
            let mut lanes = vec![0.0f32; 2 * h * LANES];
            s.fill_lanes(9, 2, 3 * LANES, &mut lanes);
            // The trait's default layout, for samplers that write only `fill`, is the same.
            struct FillOnly<'a>(&'a GaussianSampler);
            impl Sampler for FillOnly<'_> {
                fn fill(&self, seed: u64, iteration: u64, rollout: usize, out: &mut [f32]) {
                    self.0.fill(seed, iteration, rollout, out)
                }
            }
            let mut by_default = vec![0.0f32; 2 * h * LANES];
            FillOnly(&s).fill_lanes(9, 2, 3 * LANES, &mut by_default);
            assert!(by_default
                .iter()
                .zip(&lanes)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
            let mut one = vec![0.0f32; 2 * h];
            for lane in 0..LANES {
                s.fill(9, 2, 3 * LANES + lane, &mut one);
                for t in 0..h {
                    assert_eq!(one[2 * t].to_bits(), lanes[2 * t * LANES + lane].to_bits());
                    assert_eq!(
                        one[2 * t + 1].to_bits(),
                        lanes[(2 * t + 1) * LANES + lane].to_bits()
                    );
                }
            }
        }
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
