use crate::{Cost, Dynamics, ModelControl, ModelState, Sampler};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The 5-point Savitzky-Golay smoothing filter applied to the control sequence.
const SAVITZKY_GOLAY: [f32; 5] = [-3.0 / 35.0, 12.0 / 35.0, 17.0 / 35.0, 12.0 / 35.0, -3.0 / 35.0];
/// Rollouts processed together by one task (keeps scheduling overhead small).
const ROLLOUTS_PER_TASK: usize = 32;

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
        }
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
    pub fn new(config: MppiConfig, dynamics: D, cost: C, sampler: S, seed: u64) -> Result<Self, MppiError> {
        let bad = |field, message: String| Err(MppiError::Config { field, message });
        if config.rollouts == 0 || config.rollouts > 1 << 20 {
            return bad("rollouts", format!("must be in 1..{}, got {}", 1 << 20, config.rollouts));
        }
        if config.horizon < 5 || config.horizon > 10_000 {
            return bad("horizon", format!("must be in 5..10000, got {}", config.horizon));
        }
        if !(config.dt > 0.0 && config.dt <= 0.2) {
            return bad("dt", format!("must be in (0, 0.2] s, got {}", config.dt));
        }
        if !(config.gamma > 0.0 && config.gamma.is_finite()) {
            return bad("gamma", format!("must be positive, got {}", config.gamma));
        }
        if !(config.steering_std >= 0.0 && config.throttle_std >= 0.0) {
            return bad("steering_std", "noise must not be negative".into());
        }
        for (field, l) in [("steering_limits", config.steering_limits), ("throttle_limits", config.throttle_limits)] {
            if !(l[0] < l[1] && l[0] >= -1.0 && l[1] <= 1.0) {
                return bad(field, format!("need -1 <= min < max <= 1, got {l:?}"));
            }
        }
        if config.iterations == 0 {
            return bad("iterations", "must be at least 1".into());
        }
        let n = config.rollouts;
        let h = config.horizon;
        Ok(Mppi { nominal: vec![ModelControl::default(); h], noise: vec![0.0; n * h * 2], costs: vec![0.0; n], config, dynamics, cost, sampler, seed, iteration: 0 })
    }

    /// The settings.
    pub fn config(&self) -> &MppiConfig {
        &self.config
    }

    /// The cost (to change its objective during a run).
    pub fn cost_mut(&mut self) -> &mut C {
        &mut self.cost
    }

    /// The dynamics model.
    pub fn dynamics(&self) -> &D {
        &self.dynamics
    }

    /// The current nominal control sequence.
    pub fn nominal(&self) -> &[ModelControl] {
        &self.nominal
    }

    /// Forgets the nominal sequence (after a reset of the car).
    pub fn reset(&mut self) {
        self.nominal.iter_mut().for_each(|u| *u = ModelControl::default());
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
        let (cfg, dynamics, cost, sampler, nominal) = (&self.config, &self.dynamics, &self.cost, &self.sampler, &self.nominal);
        let (seed, iteration) = (self.seed, self.iteration);
        self.iteration += 1;
        let [s_lo, s_hi] = cfg.steering_limits;
        let [t_lo, t_hi] = cfg.throttle_limits;
        let dt = cfg.dt;

        // Rollouts: each writes only its own noise (made feasible) and its own cost.
        self.noise
            .par_chunks_mut(2 * h * ROLLOUTS_PER_TASK)
            .zip(self.costs.par_chunks_mut(ROLLOUTS_PER_TASK))
            .enumerate()
            .for_each(|(task, (noise, costs))| {
                for (j, (eps, out)) in noise.chunks_exact_mut(2 * h).zip(costs.iter_mut()).enumerate() {
                    let k = task * ROLLOUTS_PER_TASK + j;
                    sampler.fill(seed, iteration, k, eps);
                    let mut x = *x0;
                    let mut total = 0.0f32;
                    for t in 0..h {
                        let n = nominal[t];
                        let u = ModelControl {
                            steering: (n.steering + eps[2 * t]).clamp(s_lo, s_hi),
                            throttle: (n.throttle + eps[2 * t + 1]).clamp(t_lo, t_hi),
                        };
                        // Store the noise actually applied, so the update stays feasible.
                        eps[2 * t] = u.steering - n.steering;
                        eps[2 * t + 1] = u.throttle - n.throttle;
                        dynamics.step(&mut x, u, dt);
                        total += cost.running(&x, u, t);
                    }
                    *out = if total.is_finite() { total } else { f32::MAX };
                }
            });

        // Weights in a fixed order.
        let min_cost = self.costs.iter().cloned().fold(f32::INFINITY, f32::min);
        let gamma = cfg.gamma;
        let weights: Vec<f32> = self.costs.iter().map(|&c| (-(gamma * (c - min_cost))).exp()).collect();
        let norm: f32 = weights.iter().sum();
        let ess = norm * norm / weights.iter().map(|w| w * w).sum::<f32>();

        // Weighted mean of the noise, one time step per task: deterministic for any thread count.
        let noise = &self.noise;
        let delta: Vec<(f32, f32)> = (0..h)
            .into_par_iter()
            .map(|t| {
                let (mut ds, mut dth) = (0.0f32, 0.0f32);
                for (k, w) in weights.iter().enumerate() {
                    if *w > 1e-12 {
                        ds += w * noise[k * 2 * h + 2 * t];
                        dth += w * noise[k * 2 * h + 2 * t + 1];
                    }
                }
                (ds / norm, dth / norm)
            })
            .collect();
        let updated: Vec<ModelControl> = self.nominal.iter().zip(&delta).map(|(n, d)| ModelControl { steering: n.steering + d.0, throttle: n.throttle + d.1 }).collect();
        // Savitzky-Golay smoothing, edges padded with the end values.
        for t in 0..h {
            let mut s = ModelControl::default();
            for (i, c) in SAVITZKY_GOLAY.iter().enumerate() {
                let j = (t as isize + i as isize - 2).clamp(0, h as isize - 1) as usize;
                s.steering += c * updated[j].steering;
                s.throttle += c * updated[j].throttle;
            }
            self.nominal[t] = ModelControl { steering: s.steering.clamp(s_lo, s_hi), throttle: s.throttle.clamp(t_lo, t_hi) };
        }
        MppiStats { min_cost, effective_samples: ess }
    }
}
