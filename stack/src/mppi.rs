use crate::{Cost, Dynamics, LaneControl, LaneState, ModelControl, ModelState, Sampler, LANES};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The 5-point Savitzky-Golay smoothing filter applied to the control sequence.
const SAVITZKY_GOLAY: [f32; 5] = [
    -3.0 / 35.0,
    12.0 / 35.0,
    17.0 / 35.0,
    12.0 / 35.0,
    -3.0 / 35.0,
];
/// Lane groups processed by one task (keeps scheduling overhead small).
const GROUPS_PER_TASK: usize = 2;

/// Settings of the MPPI controller (AutoRally's defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MppiConfig {
    /// Sampled control sequences per iteration.
    pub rollouts: usize,
    /// Steps in the horizon.
    pub horizon: usize,
    /// Length of one step, s.
    pub dt: f32,
    /// Exploration noise, steering.
    pub steering_std: f32,
    /// Exploration noise, throttle.
    pub throttle_std: f32,
    /// Inverse temperature gamma: weights exp(-gamma * (S - S_min)).
    pub gamma: f32,
    /// Steering limits [min, max].
    pub steering_limits: [f32; 2],
    /// Throttle limits [min, max].
    pub throttle_limits: [f32; 2],
    /// Optimisation iterations per control step.
    pub iterations: usize,
    /// Floor on the effective number of rollouts, as a fraction of the rollouts: when the
    /// weights at `gamma` would concentrate on fewer, gamma is lowered until they do not
    /// (0 keeps gamma fixed, exactly as the paper). Without it one sample's noise becomes the
    /// command whenever the costs spread widely, as they do in race mode.
    pub min_effective_fraction: f32,
    /// Time constant of the exploration noise, s: each rollout's noise is a first-order
    /// (Ornstein-Uhlenbeck) process with this correlation time and the stds above, so samples
    /// are smooth alternatives rather than step-to-step jitter (0: white noise, as the paper).
    /// The controller itself does not read it: build its sampler with
    /// [`crate::GaussianSampler::for_config`].
    pub noise_correlation_s: f32,
}

impl Default for MppiConfig {
    fn default() -> Self {
        MppiConfig {
            rollouts: 1920,
            horizon: 100,
            dt: 0.02,
            steering_std: 0.275,
            throttle_std: 0.3,
            gamma: 0.15,
            steering_limits: [-0.99, 0.99],
            throttle_limits: [-0.99, 0.65],
            iterations: 1,
            min_effective_fraction: 0.01,
            noise_correlation_s: 0.0,
        }
    }
}

impl MppiConfig {
    /// Checks every setting's range; the error names the field. [`Mppi::new`] calls it, and a
    /// scenario loader can call it first to report the field where the file sets it.
    pub fn validate(&self) -> Result<(), MppiError> {
        let bad = |field, message: String| Err(MppiError::Config { field, message });
        if self.rollouts == 0 || self.rollouts > 1 << 20 {
            return bad(
                "rollouts",
                format!("must be in 1..{}, got {}", 1 << 20, self.rollouts),
            );
        }
        if self.horizon < 5 || self.horizon > 10_000 {
            return bad(
                "horizon",
                format!("must be in 5..10000, got {}", self.horizon),
            );
        }
        if !(self.dt > 0.0 && self.dt <= 0.2) {
            return bad("dt", format!("must be in (0, 0.2] s, got {}", self.dt));
        }
        if !(self.gamma > 0.0 && self.gamma.is_finite()) {
            return bad("gamma", format!("must be positive, got {}", self.gamma));
        }
        if !(self.steering_std >= 0.0 && self.throttle_std >= 0.0) {
            return bad("steering_std", "noise must not be negative".into());
        }
        for (field, l) in [
            ("steering_limits", self.steering_limits),
            ("throttle_limits", self.throttle_limits),
        ] {
            if !(l[0] < l[1] && l[0] >= -1.0 && l[1] <= 1.0) {
                return bad(field, format!("need -1 <= min < max <= 1, got {l:?}"));
            }
        }
        if !(self.noise_correlation_s >= 0.0 && self.noise_correlation_s.is_finite()) {
            return bad(
                "noise_correlation_s",
                format!("must not be negative, got {} s", self.noise_correlation_s),
            );
        }
        if !(0.0..=0.5).contains(&self.min_effective_fraction) {
            return bad(
                "min_effective_fraction",
                format!("must be in 0..0.5, got {}", self.min_effective_fraction),
            );
        }
        if self.iterations == 0 {
            return bad("iterations", "must be at least 1".into());
        }
        Ok(())
    }
}

/// Why a controller could not be built.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum MppiError {
    /// A setting is out of range.
    #[error("MPPI setting `{field}`: {message}")]
    Config {
        /// The field.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
}

/// What one optimisation produced, for diagnostics.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MppiStats {
    /// Lowest rollout cost.
    pub min_cost: f32,
    /// Effective number of rollouts (1 / sum of squared normalised weights).
    pub effective_samples: f32,
    /// The inverse temperature used.
    pub gamma: f32,
}

/// Model predictive path integral control, generic over dynamics, cost and sampling.
pub struct Mppi<D: Dynamics, C: Cost, S: Sampler> {
    config: MppiConfig,
    dynamics: D,
    cost: C,
    sampler: S,
    seed: u64,
    iteration: u64,
    /// The nominal control sequence (warm-started by shifting).
    nominal: Vec<ModelControl>,
    noise: Vec<f32>,
    costs: Vec<f32>,
}

impl<D: Dynamics, C: Cost, S: Sampler> Mppi<D, C, S> {
    /// A controller; `seed` keys its sampling stream.
    pub fn new(
        config: MppiConfig,
        dynamics: D,
        cost: C,
        sampler: S,
        seed: u64,
    ) -> Result<Self, MppiError> {
        config.validate()?;
        // Rollouts run in groups of LANES; the count is padded up and the padding ignored.
        let n = config.rollouts.div_ceil(LANES) * LANES;
        let h = config.horizon;
        Ok(Mppi {
            nominal: vec![ModelControl::default(); h],
            noise: vec![0.0; n * h * 2],
            costs: vec![0.0; n],
            config,
            dynamics,
            cost,
            sampler,
            seed,
            iteration: 0,
        })
    }

    /// The cost, to change between iterations (a new planning map).
    pub fn cost_mut(&mut self) -> &mut C {
        &mut self.cost
    }

    /// The settings.
    pub fn config(&self) -> &MppiConfig {
        &self.config
    }

    /// Runs the optimisation from `state`, returns the command to apply now and shifts the
    /// nominal sequence by one step for the next call.
    pub fn compute(&mut self, state: &ModelState) -> (ModelControl, MppiStats) {
        let mut stats = MppiStats::default();
        for _ in 0..self.config.iterations {
            stats = self.optimise(state);
        }
        let u0 = self.nominal[0];
        self.nominal.rotate_left(1);
        let last = self.nominal.len() - 1;
        self.nominal[last] = self.nominal[last - 1];
        (u0, stats)
    }

    fn optimise(&mut self, x0: &ModelState) -> MppiStats {
        let h = self.config.horizon;
        let k_real = self.config.rollouts;
        let job = RolloutJob {
            dynamics: &self.dynamics,
            cost: &self.cost,
            sampler: &self.sampler,
            nominal: &self.nominal,
            x0: *x0,
            seed: self.seed,
            iteration: self.iteration,
            steering_limits: self.config.steering_limits,
            throttle_limits: self.config.throttle_limits,
            dt: self.config.dt,
        };
        self.iteration += 1;
        let [s_lo, s_hi] = self.config.steering_limits;
        let [t_lo, t_hi] = self.config.throttle_limits;

        // Rollouts: each group of LANES writes only its own noise (made feasible) and costs.
        self.noise
            .par_chunks_mut(2 * h * LANES * GROUPS_PER_TASK)
            .zip(self.costs.par_chunks_mut(LANES * GROUPS_PER_TASK))
            .enumerate()
            .for_each(|(task, (noise, costs))| {
                for (g, (eps, out)) in noise
                    .chunks_mut(2 * h * LANES)
                    .zip(costs.chunks_mut(LANES))
                    .enumerate()
                {
                    job.run_group((task * GROUPS_PER_TASK + g) * LANES, eps, out);
                }
            });
        // Padding rollouts (beyond the count asked for) get no weight.
        self.costs[k_real..]
            .iter_mut()
            .for_each(|c| *c = f32::INFINITY);

        // Weights in a fixed order.
        let min_cost = self.costs.iter().cloned().fold(f32::INFINITY, f32::min);
        let gamma = effective_gamma(
            &self.costs[..k_real],
            min_cost,
            self.config.gamma,
            self.config.min_effective_fraction * k_real as f32,
        );
        let weights: Vec<f32> = self
            .costs
            .iter()
            .map(|&c| (-(gamma * (c - min_cost))).exp())
            .collect();
        let norm: f32 = weights.iter().sum();
        let ess = norm * norm / weights.iter().map(|w| w * w).sum::<f32>();

        // Weighted mean of the noise, one time step per task: deterministic for any thread count.
        let noise = &self.noise;
        let delta: Vec<(f32, f32)> = (0..h)
            .into_par_iter()
            .map(|t| {
                let (mut ds, mut dth) = (0.0f32, 0.0f32);
                for (k, w) in weights.iter().enumerate().take(k_real) {
                    if *w > 1e-12 {
                        ds += w * noise[k * 2 * h + 2 * t];
                        dth += w * noise[k * 2 * h + 2 * t + 1];
                    }
                }
                (ds / norm, dth / norm)
            })
            .collect();
        let updated: Vec<ModelControl> = self
            .nominal
            .iter()
            .zip(&delta)
            .map(|(n, d)| ModelControl {
                steering: n.steering + d.0,
                throttle: n.throttle + d.1,
            })
            .collect();
        // Savitzky-Golay smoothing, edges padded with the end values.
        for t in 0..h {
            let mut s = ModelControl::default();
            for (i, c) in SAVITZKY_GOLAY.iter().enumerate() {
                let j = (t as isize + i as isize - 2).clamp(0, h as isize - 1) as usize;
                s.steering += c * updated[j].steering;
                s.throttle += c * updated[j].throttle;
            }
            self.nominal[t] = ModelControl {
                steering: s.steering.clamp(s_lo, s_hi),
                throttle: s.throttle.clamp(t_lo, t_hi),
            };
        }
        MppiStats {
            min_cost,
            effective_samples: ess,
            gamma,
        }
    }
}

/// Everything one group of rollouts reads.
struct RolloutJob<'a, D, C, S> {
    dynamics: &'a D,
    cost: &'a C,
    sampler: &'a S,
    nominal: &'a [ModelControl],
    x0: ModelState,
    seed: u64,
    iteration: u64,
    steering_limits: [f32; 2],
    throttle_limits: [f32; 2],
    dt: f32,
}

impl<D: Dynamics, C: Cost, S: Sampler> RolloutJob<'_, D, C, S> {
    /// Runs rollouts `first..first + LANES`: fills their noise into `eps` (LANES blocks of
    /// 2 * horizon), rolls them out in lock-step and writes their costs.
    fn run_group(&self, first: usize, eps: &mut [f32], costs: &mut [f32]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
            {
                // SAFETY: the CPU was just checked for the features the function enables.
                unsafe { self.run_group_avx512(first, eps, costs) };
                return;
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                // SAFETY: the CPU was just checked for the features the function enables.
                unsafe { self.run_group_avx2(first, eps, costs) };
                return;
            }
        }
        self.run_group_portable(first, eps, costs);
    }

    /// The same code compiled with AVX-512 enabled (picked at run time; map lookups become
    /// vector gathers). Floating-point results equal the portable path: every operation is
    /// IEEE-exact and Rust never contracts a * b + c into an FMA on its own.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
    unsafe fn run_group_avx512(&self, first: usize, eps: &mut [f32], costs: &mut [f32]) {
        self.run_group_portable(first, eps, costs);
    }

    /// The AVX2 build of the same code.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn run_group_avx2(&self, first: usize, eps: &mut [f32], costs: &mut [f32]) {
        self.run_group_portable(first, eps, costs);
    }

    #[inline(always)]
    fn run_group_portable(&self, first: usize, eps: &mut [f32], costs: &mut [f32]) {
        let h = self.nominal.len();
        for (i, block) in eps.chunks_exact_mut(2 * h).enumerate() {
            self.sampler
                .fill(self.seed, self.iteration, first + i, block);
        }
        let [s_lo, s_hi] = self.steering_limits;
        let [t_lo, t_hi] = self.throttle_limits;
        let mut x = LaneState::splat(&self.x0);
        let mut totals = [0.0f32; LANES];
        let mut u = LaneControl::default();
        for t in 0..h {
            let n = self.nominal[t];
            for i in 0..LANES {
                let e = &mut eps[i * 2 * h + 2 * t..i * 2 * h + 2 * t + 2];
                let steering = (n.steering + e[0]).clamp(s_lo, s_hi);
                let throttle = (n.throttle + e[1]).clamp(t_lo, t_hi);
                // Keep the noise actually applied, so the update stays within the limits.
                e[0] = steering - n.steering;
                e[1] = throttle - n.throttle;
                u.steering[i] = steering;
                u.throttle[i] = throttle;
            }
            self.dynamics.step_lanes(&mut x, &u, self.dt);
            self.cost.running_lanes(&x, &u, t, &mut totals);
        }
        for (c, t) in costs.iter_mut().zip(totals) {
            *c = if t.is_finite() { t } else { f32::MAX };
        }
    }
}

/// The largest inverse temperature, at most `gamma`, whose weights keep an effective sample size
/// of at least `min_ess` (bisection in log space; deterministic).
fn effective_gamma(costs: &[f32], min_cost: f32, gamma: f32, min_ess: f32) -> f32 {
    let ess = |g: f32| {
        let (mut s, mut s2) = (0.0f64, 0.0f64);
        for &c in costs {
            let w = (-(g * (c - min_cost))).exp() as f64;
            s += w;
            s2 += w * w;
        }
        (s * s / s2) as f32
    };
    if min_ess <= 1.0 || ess(gamma) >= min_ess {
        return gamma;
    }
    let (mut lo, mut hi) = ((gamma * 1e-6).ln(), gamma.ln());
    for _ in 0..24 {
        let mid = 0.5 * (lo + hi);
        if ess(mid.exp()) >= min_ess {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo.exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_out_of_range_are_refused_by_name() {
        assert_eq!(MppiConfig::default().validate(), Ok(()));
        let field = |c: MppiConfig| match c.validate() {
            Err(MppiError::Config { field, .. }) => field,
            Ok(()) => "accepted",
        };
        let d = MppiConfig::default;
        assert_eq!(field(MppiConfig { rollouts: 0, ..d() }), "rollouts");
        assert_eq!(field(MppiConfig { gamma: -1.0, ..d() }), "gamma");
        assert_eq!(
            field(MppiConfig {
                noise_correlation_s: -0.1,
                ..d()
            }),
            "noise_correlation_s"
        );
        assert_eq!(
            field(MppiConfig {
                noise_correlation_s: f32::INFINITY,
                ..d()
            }),
            "noise_correlation_s"
        );
    }
}
