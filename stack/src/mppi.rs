use crate::simd::Kernel;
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
    /// Adds information-theoretic MPPI's control cost to each rollout (Williams et al. 2017, as
    /// AutoRally runs it): (1 / gamma) * sum over steps of u^T Sigma^-1 eps, the nominal command
    /// `u` against the applied noise `eps` under the sampling covariance. Off by default (the
    /// paper's cost as written).
    pub control_cost: bool,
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
            control_cost: false,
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
        if self.control_cost && !(self.steering_std > 0.0 && self.throttle_std > 0.0) {
            return bad(
                "control_cost",
                "the control cost divides by the noise's variance: both stds must be positive"
                    .into(),
            );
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
    /// The state and the nominal sequence the last iteration sampled around, and the sequence
    /// it gave (before the shift): what [`Mppi::preview`] draws.
    last_x0: ModelState,
    last_base: Vec<ModelControl>,
    last_plan: Vec<ModelControl>,
}

/// The paths of the last optimisation: the plan it gave and some of its sampled rollouts, map
/// (x, y) every few steps from the state it planned from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MppiPreview {
    /// The optimised control sequence driven by the planning model.
    pub plan: Vec<[f32; 2]>,
    /// Sampled rollouts of the last iteration, as they were evaluated.
    pub rollouts: Vec<Vec<[f32; 2]>>,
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
            last_x0: ModelState::default(),
            last_base: vec![ModelControl::default(); h],
            last_plan: vec![ModelControl::default(); h],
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
        self.cost.start(state);
        for _ in 0..self.config.iterations {
            stats = self.optimise(state);
        }
        let u0 = self.nominal[0];
        self.last_plan.copy_from_slice(&self.nominal);
        self.nominal.rotate_left(1);
        let last = self.nominal.len() - 1;
        self.nominal[last] = self.nominal[last - 1];
        (u0, stats)
    }

    /// The last optimisation's plan with time-varying LQR gains along it
    /// ([`crate::tracking`]), from the state it planned from; `None` before the first.
    pub fn tracking_plan(&self, cfg: &crate::FeedbackConfig) -> Option<crate::TrackingPlan> {
        (self.iteration > 0).then(|| {
            crate::simd::run(TrackingKernel {
                dynamics: &self.dynamics,
                x0: &self.last_x0,
                plan: &self.last_plan,
                dt: self.config.dt,
                limits: [self.config.steering_limits, self.config.throttle_limits],
                cfg,
            })
        })
    }

    /// The paths of the last optimisation (none before the first): its plan and `rollouts`
    /// of its samples spread evenly over them, a point every `stride` steps. Costs a few
    /// scalar rollouts; only recordings ask for it.
    pub fn preview(&self, rollouts: usize, stride: usize) -> MppiPreview {
        if self.iteration == 0 {
            return MppiPreview::default();
        }
        let h = self.config.horizon;
        let stride = stride.max(1);
        let drive = |controls: &mut dyn FnMut(usize) -> ModelControl| {
            let mut x = self.last_x0;
            let mut path = vec![[x.x, x.y]];
            for t in 0..h {
                self.dynamics.step(&mut x, controls(t), self.config.dt);
                if (t + 1) % stride == 0 || t + 1 == h {
                    path.push([x.x, x.y]);
                }
            }
            path
        };
        let plan = drive(&mut |t| self.last_plan[t]);
        let k_real = self.config.rollouts;
        let n = rollouts.min(k_real);
        let rollouts = (0..n)
            .map(|i| {
                let k = i * k_real / n.max(1);
                let (g, l) = (k / LANES, k % LANES);
                let block = &self.noise[g * 2 * h * LANES..(g + 1) * 2 * h * LANES];
                // The noise kept is the noise applied (within the limits), so base + noise is
                // the rollout's control as evaluated.
                drive(&mut |t| ModelControl {
                    steering: self.last_base[t].steering + block[2 * t * LANES + l],
                    throttle: self.last_base[t].throttle + block[(2 * t + 1) * LANES + l],
                })
            })
            .collect();
        MppiPreview { plan, rollouts }
    }

    fn optimise(&mut self, x0: &ModelState) -> MppiStats {
        self.last_x0 = *x0;
        self.last_base.copy_from_slice(&self.nominal);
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
            control_cost: self.config.control_cost.then(|| {
                let lambda = 1.0 / self.config.gamma;
                [
                    lambda / (self.config.steering_std * self.config.steering_std),
                    lambda / (self.config.throttle_std * self.config.throttle_std),
                ]
            }),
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
        let mut weights = vec![0.0f32; self.costs.len()];
        let (norm, ess) = crate::simd::run(Weights {
            costs: &self.costs,
            min_cost,
            gamma,
            out: &mut weights,
        });
        let norm = norm as f32;

        // Weighted mean of the noise: each task sums a fixed run of groups into lane
        // accumulators laid out like the noise (contiguous reads), then the partial sums are
        // added in task order and the lanes in lane order. The grouping is a constant, so the
        // result has the same bits for any thread count.
        let stride = 2 * h * LANES;
        let partials: Vec<Vec<f32>> = self
            .noise
            .par_chunks(stride * MEAN_GROUPS_PER_TASK)
            .zip(weights.par_chunks(LANES * MEAN_GROUPS_PER_TASK))
            .map(|(noise, weights)| {
                crate::simd::run(PartialMean {
                    noise,
                    weights,
                    stride,
                })
            })
            .collect();
        let delta: Vec<(f32, f32)> = (0..h)
            .map(|t| {
                let (mut ds, mut dth) = (0.0f32, 0.0f32);
                for p in &partials {
                    for l in 0..LANES {
                        ds += p[2 * t * LANES + l];
                        dth += p[(2 * t + 1) * LANES + l];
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
            effective_samples: ess as f32,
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
    /// lambda / sigma^2 for steering and throttle, when the control cost is on.
    control_cost: Option<[f32; 2]>,
}

impl<D: Dynamics, C: Cost, S: Sampler> RolloutJob<'_, D, C, S> {
    /// Runs rollouts `first..first + LANES`: fills their noise into `eps` (laid out by step,
    /// channel and lane), rolls them out in lock-step and writes their costs; compiled for the
    /// widest vector instruction set the CPU has.
    fn run_group(&self, first: usize, eps: &mut [f32], costs: &mut [f32]) {
        crate::simd::run(GroupKernel {
            job: self,
            first,
            eps,
            costs,
        });
    }

    #[inline(always)]
    fn run_group_lanes(&self, first: usize, eps: &mut [f32], costs: &mut [f32]) {
        self.sampler
            .fill_lanes(self.seed, self.iteration, first, eps);
        let [s_lo, s_hi] = self.steering_limits;
        let [t_lo, t_hi] = self.throttle_limits;
        let mut x = LaneState::splat(&self.x0);
        let mut totals = [0.0f32; LANES];
        let mut u = LaneControl::default();
        for (t, step) in eps.chunks_exact_mut(2 * LANES).enumerate() {
            let n = self.nominal[t];
            let (steer, throttle) = step.split_at_mut(LANES);
            for i in 0..LANES {
                let s = (n.steering + steer[i]).clamp(s_lo, s_hi);
                let th = (n.throttle + throttle[i]).clamp(t_lo, t_hi);
                // Keep the noise actually applied, so the update stays within the limits.
                steer[i] = s - n.steering;
                throttle[i] = th - n.throttle;
                u.steering[i] = s;
                u.throttle[i] = th;
            }
            if let Some([ws, wt]) = self.control_cost {
                let (us, ut) = (n.steering * ws, n.throttle * wt);
                for i in 0..LANES {
                    totals[i] += us * steer[i] + ut * throttle[i];
                }
            }
            self.dynamics.step_lanes(&mut x, &u, self.dt);
            self.cost.running_lanes(&x, &u, t, &mut totals);
        }
        for (c, t) in costs.iter_mut().zip(totals) {
            *c = if t.is_finite() { t } else { f32::MAX };
        }
    }
}

/// One group's rollouts as a [`Kernel`].
struct GroupKernel<'j, 'a, D, C, S> {
    job: &'j RolloutJob<'a, D, C, S>,
    first: usize,
    eps: &'j mut [f32],
    costs: &'j mut [f32],
}

impl<D: Dynamics, C: Cost, S: Sampler> Kernel for GroupKernel<'_, '_, D, C, S> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        self.job.run_group_lanes(self.first, self.eps, self.costs);
    }
}

/// [`crate::tracking::tracking_plan`] as a [`Kernel`]: the model's fused multiply-adds are then
/// instructions, not library calls, on CPUs that have them.
struct TrackingKernel<'a, D> {
    dynamics: &'a D,
    x0: &'a ModelState,
    plan: &'a [ModelControl],
    dt: f32,
    limits: [[f32; 2]; 2],
    cfg: &'a crate::FeedbackConfig,
}

impl<D: Dynamics> Kernel for TrackingKernel<'_, D> {
    type Output = crate::TrackingPlan;
    #[inline(always)]
    fn run(self) -> crate::TrackingPlan {
        crate::tracking::tracking_plan(
            self.dynamics,
            self.x0,
            self.plan,
            self.dt,
            self.limits,
            self.cfg,
        )
    }
}

/// Groups of rollouts whose weighted noise one task sums.
const MEAN_GROUPS_PER_TASK: usize = 8;

/// The weighted sum of the noise of a run of groups, per step, channel and lane.
struct PartialMean<'a> {
    noise: &'a [f32],
    weights: &'a [f32],
    /// Length of a group's block.
    stride: usize,
}

impl Kernel for PartialMean<'_> {
    type Output = Vec<f32>;
    #[inline(always)]
    fn run(self) -> Vec<f32> {
        let mut acc = vec![0.0f32; self.stride];
        for (block, w) in self
            .noise
            .chunks_exact(self.stride)
            .zip(self.weights.chunks_exact(LANES))
        {
            let w: &[f32; LANES] = w.try_into().unwrap();
            // One flat loop over the block, each element's weight that of its lane: the loop
            // vectorises along the contiguous elements, a vector of weights per vector of
            // noise. Written per lane group (a loop over the groups, 16 lanes inside) the
            // compiler vectorised the loop over the groups instead, with gathers and
            // scatters, and this sum took a fifth of a one-thread optimisation.
            for (i, (a, &e)) in acc.iter_mut().zip(block).enumerate() {
                *a += w[i % LANES] * e;
            }
        }
        acc
    }
}

/// The rollouts' weights exp(-gamma (cost - min)) into `out` (padding rollouts, at an infinite
/// cost, get 0), with their sum and effective sample size, sums in f64 in a fixed order.
struct Weights<'a> {
    costs: &'a [f32],
    min_cost: f32,
    gamma: f32,
    out: &'a mut [f32],
}

impl Kernel for Weights<'_> {
    type Output = (f64, f64);
    #[inline(always)]
    fn run(self) -> (f64, f64) {
        // The weights first, then their sums: in one loop the sums' order (fixed, so the bits
        // are) kept the exponentials scalar too; apart, the exponentials vectorise.
        debug_assert_eq!(self.out.len(), self.costs.len(), "a weight per cost");
        for (w, &c) in self.out.iter_mut().zip(self.costs) {
            // exp_neg maps an infinite cost (argument -inf) to its floor, e^-87: zero it.
            let v = crate::fastmath::exp_neg(-(self.gamma * (c - self.min_cost)));
            *w = if c.is_finite() { v } else { 0.0 };
        }
        let (mut s, mut s2) = (0.0f64, 0.0f64);
        for &v in self.out.iter() {
            s += v as f64;
            s2 += v as f64 * v as f64;
        }
        (s, s * s / s2)
    }
}

/// The largest inverse temperature, at most `gamma`, whose weights keep an effective sample size
/// of at least `min_ess` (bisection in log space to 0.1% of gamma; deterministic).
fn effective_gamma(costs: &[f32], min_cost: f32, gamma: f32, min_ess: f32) -> f32 {
    let mut scratch = vec![0.0f32; costs.len()];
    let mut ess = |g: f32| {
        crate::simd::run(Weights {
            costs,
            min_cost,
            gamma: g,
            out: &mut scratch,
        })
        .1 as f32
    };
    if min_ess <= 1.0 || ess(gamma) >= min_ess {
        return gamma;
    }
    // From gamma * 1e-6 up to gamma: ln(1e6) = 13.8 halved 14 times is 0.1%.
    let (mut lo, mut hi) = ((gamma * 1e-6).ln(), gamma.ln());
    for _ in 0..14 {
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

    /// A running cost of zero: the rollout's total is then the control cost alone.
    struct NoCost;
    impl Cost for NoCost {
        fn running(&self, _: &ModelState, _: ModelControl, _: usize) -> f32 {
            0.0
        }
    }

    #[test]
    fn the_control_cost_is_lambda_times_u_sigma_inverse_eps_and_off_means_none() {
        let cfg = |on: bool| MppiConfig {
            rollouts: 32,
            horizon: 10,
            control_cost: on,
            ..MppiConfig::default()
        };
        let model = crate::SingleTrack::new(crate::SingleTrackParams::nominal());
        let x0 = ModelState {
            vx: 5.0,
            ..Default::default()
        };
        let nominal = ModelControl {
            steering: 0.3,
            throttle: -0.2,
        };
        let run = |on: bool| {
            let c = cfg(on);
            let sampler = crate::GaussianSampler::for_config(&c);
            let mut m = Mppi::new(c, model.clone(), NoCost, sampler, 7).unwrap();
            m.nominal.iter_mut().for_each(|u| *u = nominal);
            m.optimise(&x0);
            m
        };
        let off = run(false);
        assert!(off.costs[..32].iter().all(|&c| c == 0.0));
        let on = run(true);
        let c = cfg(true);
        let lambda = 1.0 / c.gamma as f64;
        let (vs, vt) = (
            (c.steering_std * c.steering_std) as f64,
            (c.throttle_std * c.throttle_std) as f64,
        );
        let h = c.horizon;
        for k in 0..32 {
            let (g, l) = (k / LANES, k % LANES);
            let block = &on.noise[g * 2 * h * LANES..(g + 1) * 2 * h * LANES];
            let want: f64 = (0..h)
                .map(|t| {
                    let es = block[2 * t * LANES + l] as f64;
                    let et = block[(2 * t + 1) * LANES + l] as f64;
                    lambda * (nominal.steering as f64 * es / vs + nominal.throttle as f64 * et / vt)
                })
                .sum();
            let got = on.costs[k] as f64;
            assert!(
                (got - want).abs() < 1e-3 * (1.0 + want.abs()),
                "rollout {k}: {got} vs {want}"
            );
        }
        assert!(on.costs[..32].iter().any(|&c| c.abs() > 1.0));
    }
}
