use super::frame_poses::abs_difference_sums;
use super::{
    FramePoses, FrameScore, InitMode, MapPatch, ParticleFilterConfig, WheelContext, WheelModel,
};
use crate::fastmath;
use crate::sampling::{hash32, irwin_hall_normal32, keyed_hash32};
use crate::simd::Kernel;
use msgs::{ImuSample, SplitMix64, WheelSpeeds};
use std::sync::Arc;
use tracks::Track;

/// Particles handled by one task.
const CHUNK: usize = 256;

/// The filter's estimate.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Estimate {
    /// Map x, m (weighted mean).
    pub x: f64,
    /// Map y, m.
    pub y: f64,
    /// Heading, rad (circular weighted mean).
    pub yaw: f64,
    /// Body-frame longitudinal velocity, m/s.
    pub vx: f64,
    /// Body-frame lateral velocity, m/s.
    pub vy: f64,
    /// Yaw rate of the latest IMU sample, rad/s.
    pub yaw_rate: f64,
    /// Effective sample size, particles.
    pub effective_samples: f64,
}

/// The paper's SIR particle filter, structure of arrays, log-domain weights.
///
/// Every random number is drawn from a counter-based stream keyed by (seed, event, particle), so
/// the filter gives bit-identical results for any thread count.
pub struct ParticleFilter {
    config: ParticleFilterConfig,
    seed: u64,
    events: u64,
    px: Vec<f32>,
    py: Vec<f32>,
    psi: Vec<f32>,
    vx: Vec<f32>,
    vy: Vec<f32>,
    log_w: Vec<f32>,
    patch: Arc<MapPatch>,
    last_gyro_z: f32,
    /// Centre of mass to the front axle, m (the front-axle wheel model's lever).
    front_axle_m: f32,
    scratch: Vec<f32>,
    /// The image term's sums at a mark's poses, in their order, when the filter scores them
    /// itself (kept between updates: no allocation per map).
    frame_sums: Vec<f32>,
    /// The normalised weights and their effective sample size, computed when first read after
    /// the log weights change (a wheel update at 70 Hz need not normalise; the estimate at the
    /// controller's rate and the resampling read them).
    normalised: std::cell::OnceCell<(Vec<f64>, f64)>,
    updates: UpdateCounts,
    /// The particles' poses at the times of frames whose maps have not arrived yet, so that a
    /// late map is scored where each particle was when the frame was taken.
    marks: Vec<FrameMark>,
    last_best_difference: f32,
    gate: GateState,
}

/// Where the wheel-lock gate stands.
#[derive(Debug, Clone, Copy, Default)]
struct GateState {
    /// Time the gate has held samples out in a row, s.
    held_s: f32,
    /// Cleared when a hold ran out: the wheels are then believed until a sample agrees with
    /// the prediction again.
    disarmed: bool,
}

/// The front wheels' mean speed that `model` predicts for a particle moving at (v_x, v_y), with
/// the front axle moving sideways `lever` faster than the body (l_f r) and the wheels steered
/// by an angle of sine and cosine `steer` (used by [`WheelModel::FrontWheel`] only).
#[inline(always)]
fn wheel_reading(model: WheelModel, vx: f32, vy: f32, lever: f32, steer: (f32, f32)) -> f32 {
    match model {
        WheelModel::BodyForward => vx.abs(),
        WheelModel::FrontAxle => {
            let side = vy + lever;
            (vx * vx + side * side).sqrt().copysign(vx)
        }
        WheelModel::FrontWheel => vx * steer.1 + (vy + lever) * steer.0,
    }
}

/// Every particle's pose at one frame's time, kept until that frame's map arrives, and the
/// particles' ancestry since: particle k now descends from particle `ancestor[k]` of the poses.
struct FrameMark {
    id: u64,
    poses: Arc<FramePoses>,
    ancestor: Vec<u32>,
}

/// How many measurement updates a filter has applied since it was made.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UpdateCounts {
    /// Wheel-speed updates.
    pub wheels: u64,
    /// Image (local cost map) updates.
    pub images: u64,
    /// Wheel-speed samples the wheel-lock gate kept out.
    pub wheels_gated: u64,
    /// Image updates applied with sums computed beside the filter
    /// ([`ParticleFilter::update_image_scored`]), of `images`.
    pub images_scored_ahead: u64,
}

impl ParticleFilter {
    /// A filter on `track`'s schematic map (`patch`), started as `config.init` says; `start`
    /// (x, y, yaw, speed) is the known start pose when the init is `known`.
    pub fn new(
        config: ParticleFilterConfig,
        patch: MapPatch,
        track: &Track,
        start: [f64; 4],
        seed: u64,
    ) -> Self {
        let n = config.particles.max(1);
        let mut f = ParticleFilter {
            seed,
            events: 0,
            px: vec![0.0; n],
            py: vec![0.0; n],
            psi: vec![0.0; n],
            vx: vec![0.0; n],
            vy: vec![0.0; n],
            log_w: vec![0.0; n],
            patch: Arc::new(patch),
            last_gyro_z: 0.0,
            front_axle_m: 0.0,
            scratch: vec![0.0; n],
            frame_sums: Vec::new(),
            normalised: std::cell::OnceCell::new(),
            updates: UpdateCounts::default(),
            marks: Vec::new(),
            last_best_difference: f32::NAN,
            gate: GateState::default(),
            config,
        };
        f.initialise(track, start);
        f
    }

    /// The filter for a car whose front axle is `metres` ahead of its centre of mass (the
    /// lever of the yaw rate in [`WheelModel::FrontAxle`] and [`WheelModel::FrontWheel`]; 0
    /// until set).
    pub fn with_front_axle(mut self, metres: f32) -> Self {
        self.front_axle_m = metres;
        self
    }

    /// The settings.
    pub fn config(&self) -> &ParticleFilterConfig {
        &self.config
    }

    /// Particle count.
    pub fn len(&self) -> usize {
        self.px.len()
    }

    /// Whether the filter has no particles (never: at least one is kept).
    pub fn is_empty(&self) -> bool {
        self.px.is_empty()
    }

    fn stream(&self, event: u64, particle: usize) -> SplitMix64 {
        SplitMix64::new(SplitMix64::mix(
            self.seed
                ^ SplitMix64::mix(event.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ particle as u64),
        ))
    }

    fn next_event(&mut self) -> u64 {
        self.events += 1;
        self.events
    }

    /// Draws the particles anew as `config.init` says.
    pub fn initialise(&mut self, track: &Track, start: [f64; 4]) {
        let ev = self.next_event();
        self.normalised.take();
        self.marks.clear();
        self.gate = GateState::default();
        let c = track.centreline();
        for i in 0..self.px.len() {
            let mut g = self.stream(ev, i);
            let init = &self.config.init;
            let (position_std, heading_std, speed_std) =
                (init.position_std, init.heading_std, init.speed_std);
            match init.mode {
                InitMode::Known => {
                    self.px[i] = start[0] as f32 + position_std * g.next_normal() as f32;
                    self.py[i] = start[1] as f32 + position_std * g.next_normal() as f32;
                    self.psi[i] = start[2] as f32 + heading_std * g.next_normal() as f32;
                    self.vx[i] = start[3] as f32 + speed_std * g.next_normal() as f32;
                    self.vy[i] = 0.0;
                }
                InitMode::Global => {
                    let s = g.next_f64() * c.length();
                    let p = c.point_at(s);
                    let t = c.tangent_at(s);
                    let d = (g.next_f64() * 2.0 - 1.0) * c.width_at(s) / 2.0;
                    let reverse = g.next_f64() < 0.5;
                    self.px[i] = (p[0] - t[1] * d) as f32;
                    self.py[i] = (p[1] + t[0] * d) as f32;
                    self.psi[i] =
                        (c.heading_at(s) + if reverse { std::f64::consts::PI } else { 0.0 }) as f32;
                    self.vx[i] = start[3] as f32;
                    self.vy[i] = 0.0;
                }
            }
            self.log_w[i] = 0.0;
        }
    }

    /// Propagates every particle over `dt` with an IMU sample (Euler-Maruyama, the paper's motion
    /// model; the body-frame velocity derivative includes the rotating-frame term omega x v,
    /// which a specific-force reading in a turning body requires).
    pub fn propagate(&mut self, imu: &ImuSample, dt: f32) {
        let ev = self.next_event();
        let (ax, ay, wz) = (imu.accel[0] as f32, imu.accel[1] as f32, imu.gyro[2] as f32);
        self.last_gyro_z = wz;
        let sq = dt.sqrt();
        let (s_psi, s_v) = (self.config.sigma_psi * sq, self.config.sigma_v * sq);
        let key =
            SplitMix64::mix(self.seed ^ SplitMix64::mix(ev.wrapping_mul(0x9e37_79b9_7f4a_7c15)));
        // On the calling thread: at 200 Hz the work (tens of microseconds) is smaller than
        // handing it to a pool and back. Chunk by chunk as the vector kernel takes it.
        let chunks = self
            .px
            .chunks_mut(CHUNK)
            .zip(self.py.chunks_mut(CHUNK))
            .zip(self.psi.chunks_mut(CHUNK))
            .zip(self.vx.chunks_mut(CHUNK))
            .zip(self.vy.chunks_mut(CHUNK));
        chunks
            .enumerate()
            .for_each(|(k, ((((px, py), psi), vx), vy))| {
                crate::simd::run(Propagate {
                    px,
                    py,
                    psi,
                    vx,
                    vy,
                    first: (k * CHUNK) as u32,
                    key,
                    motion: [ax, ay, wz, dt],
                    sigma: [s_psi, s_v],
                });
            });
    }

    /// Weights the particles by the front wheels' mean speed W (Gaussian in the speed the
    /// [`WheelModel`] predicts minus W), for one update at the rate `wheel_sigma` is meant for.
    pub fn update_wheels(&mut self, wheels: &WheelSpeeds) {
        let rate = self.config.wheel_sigma_rate_hz;
        self.update_wheels_at(wheels, rate);
    }

    /// The wheel update of a sample from a sensor that delivers `rate_hz` samples a second:
    /// the log-likelihood is tempered by `wheel_sigma_rate_hz / rate_hz` (see the setting).
    pub fn update_wheels_at(&mut self, wheels: &WheelSpeeds, rate_hz: f32) {
        self.update_wheels_in(wheels, rate_hz, &WheelContext::UNKNOWN);
    }

    /// [`update_wheels_at`](Self::update_wheels_at) with what the actuators did meanwhile: the
    /// steering angle [`WheelModel::FrontWheel`] reads, and the brakes, on which
    /// `wheel_slip_sigma_braking_only` makes the slow side's sigma depend.
    pub fn update_wheels_in(&mut self, wheels: &WheelSpeeds, rate_hz: f32, ctx: &WheelContext) {
        let w = wheels.front_mean() as f32;
        // The project's own polynomial: the same bits on every machine (|angle| <= pi).
        let steer = fastmath::sin_cos_pi(fastmath::wrap_pi(ctx.steering_rad));
        if !self.wheel_gate_passes(w, rate_hz, steer) {
            self.updates.wheels_gated += 1;
            return;
        }
        self.normalised.take();
        self.updates.wheels += 1;
        let temper = if rate_hz > 0.0 {
            self.config.wheel_sigma_rate_hz / rate_hz
        } else {
            1.0
        };
        // e = predicted - W: positive where the wheels read slower than the particle moves.
        let inv_fast = temper / (self.config.wheel_sigma * self.config.wheel_sigma);
        let slip_side = ctx.braking || !self.config.wheel_slip_sigma_braking_only;
        let slow_sigma = if slip_side {
            self.config.wheel_slip_sigma
        } else {
            self.config.wheel_sigma
        };
        let inv_slow = temper / (slow_sigma * slow_sigma);
        let inv_of = move |e: f32| if e > 0.0 { inv_slow } else { inv_fast };
        // On the calling thread, as the propagation (a few multiply-adds a particle).
        let (model, lever) = (self.config.wheel_model, self.wheel_lever());
        self.log_w
            .iter_mut()
            .zip(self.vx.iter().zip(self.vy.iter()))
            .for_each(|(lw, (&vx, &vy))| {
                let e = wheel_reading(model, vx, vy, lever, steer) - w;
                *lw += -0.5 * e * e * inv_of(e);
            });
    }

    /// Whether the wheel-lock gate lets a sample reading `w` through (always without a gate).
    fn wheel_gate_passes(&mut self, w: f32, rate_hz: f32, steer: (f32, f32)) -> bool {
        let Some(gate) = self.config.wheel_lock_gate else {
            return true;
        };
        let short = self.predicted_front_speed(steer) - w;
        if short <= gate.margin_mps {
            self.gate = GateState::default();
            return true;
        }
        if self.gate.disarmed || self.gate.held_s >= gate.max_hold_s {
            self.gate.disarmed = true;
            return true;
        }
        let period = if rate_hz > 0.0 {
            1.0 / rate_hz
        } else {
            1.0 / self.config.wheel_sigma_rate_hz
        };
        self.gate.held_s += period;
        false
    }

    /// The weighted mean of the speed the wheel model predicts the front wheels read, m/s.
    fn predicted_front_speed(&self, steer: (f32, f32)) -> f32 {
        let (w, _) = self.weights();
        let (model, lever) = (self.config.wheel_model, self.wheel_lever());
        let sum: f64 = w
            .iter()
            .zip(self.vx.iter().zip(self.vy.iter()))
            .map(|(wi, (&vx, &vy))| wi * wheel_reading(model, vx, vy, lever, steer) as f64)
            .sum();
        sum as f32
    }

    /// The front axle's sideways speed from the yaw rate of the latest IMU sample, l_f r, m/s.
    fn wheel_lever(&self) -> f32 {
        self.front_axle_m * self.last_gyro_z
    }

    /// Weights the particles by the local cost map `observed` (row-major, the patch's layout):
    /// log p = ln(lambda) - (lambda / N) sum |M_local - I| over the N pixels of the window.
    pub fn update_image(&mut self, observed: &[f32]) {
        self.score_and_apply(observed, None, None, None);
    }

    /// Keeps every particle's pose now under `id`: the map of a frame taken now that arrives
    /// later is then scored with [`update_image_at`](Self::update_image_at) against these poses.
    /// Marks follow their particles through resampling. The poses come back, so that the
    /// image term's sums of the frame's map can be computed elsewhere as soon as the map exists
    /// ([`FrameScore::of`]) and handed to [`update_image_scored`](Self::update_image_scored).
    pub fn mark_frame(&mut self, id: u64) -> Arc<FramePoses> {
        self.marks.retain(|m| m.id != id);
        let poses = Arc::new(FramePoses {
            px: self.px.clone(),
            py: self.py.clone(),
            psi: self.psi.clone(),
        });
        self.marks.push(FrameMark {
            id,
            poses: poses.clone(),
            ancestor: (0..self.px.len() as u32).collect(),
        });
        poses
    }

    /// The schematic map the filter compares maps with (shared, so that an image term's sums
    /// can be computed beside the filter).
    pub fn patch(&self) -> &Arc<MapPatch> {
        &self.patch
    }

    /// Frames marked whose maps have not arrived.
    pub fn pending_marks(&self) -> usize {
        self.marks.len()
    }

    /// The image update for the frame marked `id`: the map is compared at each particle's pose
    /// of the frame's time and weights the particle as it is now. Without that mark (the
    /// particles were replaced since), the current poses are used. The mark is used up, and
    /// marks older than it are dropped (their maps will not come: a map is never reordered).
    pub fn update_image_at(&mut self, observed: &[f32], id: u64) {
        self.update_image_guarded(observed, id, None);
    }

    /// [`update_image_at`](Self::update_image_at), unless the map fits no particle: when even
    /// the best particle's mean absolute difference to it exceeds `max_best_difference`, the
    /// map is no view of the track near any pose the filter holds (a network's confident
    /// answer to a black or blinded frame), and the weights are left as they were. Returns
    /// whether the update was applied.
    pub fn update_image_guarded(
        &mut self,
        observed: &[f32],
        id: u64,
        max_best_difference: Option<f32>,
    ) -> bool {
        self.update_image_scored(observed, id, max_best_difference, None)
    }

    /// [`update_image_guarded`](Self::update_image_guarded), with `score` the image term's sums
    /// of `observed` at the poses [`mark_frame`](Self::mark_frame) gave for `id`, computed
    /// already: they are mapped through the particles' ancestry instead of computed again, with
    /// the same bits. They are used only while the mark stands (the particles were not replaced
    /// since) and only if they are of those very poses (the `Arc` handed out); else the update
    /// computes its own. The caller vouches that the score is of `observed` on this filter's
    /// [`patch`](Self::patch).
    pub fn update_image_scored(
        &mut self,
        observed: &[f32],
        id: u64,
        max_best_difference: Option<f32>,
        score: Option<&FrameScore>,
    ) -> bool {
        let k = self.marks.iter().position(|m| m.id == id);
        let mark = k.map(|k| {
            let m = self.marks.remove(k);
            self.marks.retain(|o| o.id > id);
            m
        });
        self.score_and_apply(observed, mark.as_ref(), max_best_difference, score)
    }

    /// The image update of `observed` at the poses of `mark` (mapped through its ancestry) or,
    /// without one, at the current poses.
    fn score_and_apply(
        &mut self,
        observed: &[f32],
        mark: Option<&FrameMark>,
        max_best_difference: Option<f32>,
        score: Option<&FrameScore>,
    ) -> bool {
        let spec = self.patch.spec();
        assert_eq!(
            observed.len(),
            spec.rows * spec.cols,
            "the observed map has the patch's layout"
        );
        let mut ahead = false;
        match mark {
            Some(m) => {
                let given = score.filter(|s| Arc::ptr_eq(s.poses(), &m.poses));
                ahead = given.is_some();
                let at_frame: &[f32] = match given {
                    Some(s) => s.sums(),
                    None => {
                        m.poses.abs_difference_sums_into(
                            &self.patch,
                            observed,
                            &mut self.frame_sums,
                        );
                        &self.frame_sums
                    }
                };
                for (out, &a) in self.scratch.iter_mut().zip(&m.ancestor) {
                    *out = at_frame[a as usize];
                }
            }
            None => abs_difference_sums(
                &self.patch,
                [&self.px, &self.py, &self.psi],
                observed,
                &mut self.scratch,
            ),
        }
        let applied = self.apply_image_sums(max_best_difference);
        if applied && ahead {
            self.updates.images_scored_ahead += 1;
        }
        applied
    }

    /// The best particle's mean absolute difference to the last map scored (NaN before any).
    pub fn last_best_difference(&self) -> f32 {
        self.last_best_difference
    }

    /// Weights the particles by the image term's sums in `scratch`:
    /// log p = ln(lambda) - (lambda / N) sum |M_local - I| over the N pixels of the window,
    /// unless the best particle's mean difference exceeds `max_best_difference`.
    fn apply_image_sums(&mut self, max_best_difference: Option<f32>) -> bool {
        // N of the likelihood is the pixels compared, so lambda keeps its meaning for any window.
        let n = self.patch.window().pixels() as f32;
        let lambda = self.config.lambda;
        let scale = lambda / n;
        let best = self.scratch.iter().cloned().fold(f32::INFINITY, f32::min) / n;
        self.last_best_difference = best;
        if max_best_difference.is_some_and(|limit| best.is_nan() || best > limit) {
            return false;
        }
        self.normalised.take();
        self.updates.images += 1;
        let ln_lambda = lambda.ln();
        for (lw, sum) in self.log_w.iter_mut().zip(&self.scratch) {
            *lw += ln_lambda - scale * sum;
        }
        true
    }

    /// Normalised weights (in a fixed order) and their effective sample size, cached until the
    /// log weights change.
    fn weights(&self) -> &(Vec<f64>, f64) {
        self.normalised.get_or_init(|| self.normalise())
    }

    /// The normalised weights and their effective sample size, computed from the log weights.
    fn normalise(&self) -> (Vec<f64>, f64) {
        let max = self.log_w.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
        let mut w: Vec<f64> = self
            .log_w
            .iter()
            .map(|l| ((l - max) as f64).exp())
            .collect();
        let sum: f64 = w.iter().sum();
        w.iter_mut().for_each(|v| *v /= sum);
        let ess = 1.0 / w.iter().map(|v| v * v).sum::<f64>();
        (w, ess)
    }

    /// The measurement updates applied so far.
    pub fn update_counts(&self) -> UpdateCounts {
        self.updates
    }

    /// Low-variance (systematic) resampling; weights return to uniform.
    pub fn resample(&mut self) {
        let ev = self.next_event();
        // Computed here when nothing cached them: through `weights()`, they would stay cached
        // after the log weights are reset below.
        let w = self.normalised.take().unwrap_or_else(|| self.normalise()).0;
        let n = self.px.len();
        let u0 = self.stream(ev, 0).next_f64() / n as f64;
        let mut idx = Vec::with_capacity(n);
        let mut c = w[0];
        let mut i = 0;
        for m in 0..n {
            let u = u0 + m as f64 / n as f64;
            while u > c && i < n - 1 {
                i += 1;
                c += w[i];
            }
            idx.push(i);
        }
        for v in [
            &mut self.px,
            &mut self.py,
            &mut self.psi,
            &mut self.vx,
            &mut self.vy,
        ] {
            let old = v.clone();
            for (dst, &j) in v.iter_mut().zip(&idx) {
                *dst = old[j];
            }
        }
        // A pending frame's poses belong to the particles' ancestors: the ancestry follows them.
        for m in &mut self.marks {
            let old = m.ancestor.clone();
            for (dst, &j) in m.ancestor.iter_mut().zip(&idx) {
                *dst = old[j];
            }
        }
        self.log_w.iter_mut().for_each(|l| *l = 0.0);
        // The weights are uniform now: nothing cached from before may survive.
        self.normalised.take();
    }

    /// The weighted mean state (circular mean for the heading).
    pub fn estimate(&self) -> Estimate {
        let (w, ess) = self.weights();
        let [x, y, s, c, vx, vy] = crate::simd::run(WeightedMeans {
            w,
            px: &self.px,
            py: &self.py,
            psi: &self.psi,
            vx: &self.vx,
            vy: &self.vy,
        });
        Estimate {
            x,
            y,
            yaw: s.atan2(c),
            vx,
            vy,
            yaw_rate: self.last_gyro_z as f64,
            effective_samples: *ess,
        }
    }

    /// The log weights (unnormalised), one per particle.
    pub fn log_weights(&self) -> &[f32] {
        &self.log_w
    }

    /// Particle `i`: (p_x, p_y, psi, v_x, v_y).
    pub fn particle(&self, i: usize) -> [f32; 5] {
        [self.px[i], self.py[i], self.psi[i], self.vx[i], self.vy[i]]
    }

    /// Replaces the particles with `states` (p_x, p_y, psi, v_x, v_y) at equal weight: for
    /// tests and for replaying a recorded filter state.
    pub fn set_particles(&mut self, states: &[[f32; 5]]) {
        let n = states.len().max(1);
        for v in [
            &mut self.px,
            &mut self.py,
            &mut self.psi,
            &mut self.vx,
            &mut self.vy,
            &mut self.log_w,
            &mut self.scratch,
        ] {
            v.resize(n, 0.0);
        }
        for (i, s) in states.iter().enumerate() {
            (self.px[i], self.py[i], self.psi[i], self.vx[i], self.vy[i]) =
                (s[0], s[1], s[2], s[3], s[4]);
        }
        self.log_w.iter_mut().for_each(|l| *l = 0.0);
        self.normalised.take();
        // Poses kept for the old particles mean nothing for the new ones.
        self.marks.clear();
    }
}

/// One chunk of particles propagated over one IMU period, as a [`Kernel`]: every particle's
/// three normal draws come from a counter-based 32-bit hash of (event, particle), which
/// vectorises on any x86-64 vector unit and keeps the bits the same for any thread count.
struct Propagate<'a> {
    px: &'a mut [f32],
    py: &'a mut [f32],
    psi: &'a mut [f32],
    vx: &'a mut [f32],
    vy: &'a mut [f32],
    /// Index of the chunk's first particle.
    first: u32,
    /// The event's key.
    key: u64,
    /// Body accelerations x, y (m/s^2), yaw rate (rad/s), period (s).
    motion: [f32; 4],
    /// Heading and velocity diffusion over the period.
    sigma: [f32; 2],
}

impl Kernel for Propagate<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let [ax, ay, wz, dt] = self.motion;
        let [s_psi, s_v] = self.sigma;
        let n = self.px.len();
        let (px, py, psi) = (&mut self.px[..n], &mut self.py[..n], &mut self.psi[..n]);
        let (vx, vy) = (&mut self.vx[..n], &mut self.vy[..n]);
        for j in 0..n {
            let base = keyed_hash32(self.key, self.first + j as u32);
            let draw = |c: u32| {
                irwin_hall_normal32(hash32(base.wrapping_add(c.wrapping_mul(0x9e37_79b9))))
            };
            let (n1, n2, n3) = (draw(1), draw(2), draw(3));
            let heading = fastmath::wrap_pi(psi[j]);
            let (s, c) = fastmath::sin_cos_pi(heading);
            px[j] += (vx[j] * c - vy[j] * s) * dt;
            py[j] += (vx[j] * s + vy[j] * c) * dt;
            psi[j] = fastmath::wrap_pi(heading + wz * dt + s_psi * n1);
            let (ux, uy) = (vx[j], vy[j]);
            vx[j] = ux + (ax + wz * uy) * dt + s_v * n2;
            vy[j] = uy + (ay - wz * ux) * dt + s_v * n3;
        }
    }
}

/// The weighted sums of the particles' position, heading sine and cosine and velocity, in
/// particle order, as a [`Kernel`] (the polynomial sine's fused multiply-adds are then
/// instructions, not library calls).
struct WeightedMeans<'a> {
    w: &'a [f64],
    px: &'a [f32],
    py: &'a [f32],
    psi: &'a [f32],
    vx: &'a [f32],
    vy: &'a [f32],
}

impl Kernel for WeightedMeans<'_> {
    type Output = [f64; 6];
    #[inline(always)]
    fn run(self) -> [f64; 6] {
        let (mut x, mut y, mut s, mut c, mut vx, mut vy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, wi) in self.w.iter().enumerate() {
            // The polynomial sine and cosine (about 1e-6): the mean heading needs no more.
            let (sp, cp) = fastmath::sin_cos_pi(fastmath::wrap_pi(self.psi[i]));
            x += wi * self.px[i] as f64;
            y += wi * self.py[i] as f64;
            s += wi * sp as f64;
            c += wi * cp as f64;
            vx += wi * self.vx[i] as f64;
            vy += wi * self.vy[i] as f64;
        }
        [x, y, s, c, vx, vy]
    }
}
