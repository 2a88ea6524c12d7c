use super::fault_state::Instant as FaultInstant;
use super::{
    DelayLine, FaultState, FilterEstimator, GroundTruthEstimator, Rate, Stage, StageTimer,
};
use crate::perception::{OraclePerception, PerceptionSource};
use crate::scenario::{CrashPolicy, EstimationMode, Scenario};
use crate::scoring::{LapScorer, Scores};
use crate::scoring_errors::{ErrorTracker, OutcomeRules, TrackContext};
use crate::RallyError;
use msgs::{derive_seed, CameraFrame, Control, Pose2, SimTime, VehicleState};
use serde::Serialize;
use sim::camera::{Camera, ChassisPose};
use sim::{Simulator, TrueState};
use stack::cost::MapView;
use stack::perception::OnnxPerception;
use stack::pf::{MapPatch, ParticleFilter};
use stack::{GaussianSampler, ModelState, Mppi, MppiStats, PaperCost, SingleTrack};
use std::collections::VecDeque;
use std::time::Instant;
use tracks::{GlobalCostMap, LocalMapSpec};

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// All laps done (or the time limit reached when no laps were asked for).
    Completed,
    /// A crash ended the run.
    Crashed,
    /// The time limit came before the laps were done.
    TimedOut,
}

/// One row of the time-series trace.
#[derive(Debug, Clone, Serialize)]
pub struct TraceRow {
    /// Simulated time, s.
    pub t: f64,
    /// True map x, m.
    pub x: f64,
    /// True map y, m.
    pub y: f64,
    /// True heading, rad.
    pub yaw: f64,
    /// Body-frame longitudinal velocity, m/s.
    pub vx: f64,
    /// Body-frame lateral velocity, m/s.
    pub vy: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
    /// Body slip angle, degrees.
    pub slip_deg: f64,
    /// Roll, degrees.
    pub roll_deg: f64,
    /// Track progress, m.
    pub s: f64,
    /// Lateral offset, m.
    pub lateral: f64,
    /// Laps completed.
    pub lap: usize,
    /// Steering command applied.
    pub steering: f64,
    /// Throttle command applied.
    pub throttle: f64,
    /// Estimated x handed to the controller, m (empty until the estimator has produced one).
    pub est_x: Option<f64>,
    /// Estimated y, m (empty until the estimator has produced one).
    pub est_y: Option<f64>,
    /// Estimated heading, rad (empty until the estimator has produced one).
    pub est_yaw: Option<f64>,
    /// Rear wheels' mean surface speed, m/s.
    pub rear_wheel_speed: f64,
    /// Lowest MPPI rollout cost of the latest optimisation.
    pub mppi_min_cost: f64,
    /// Effective rollouts of the latest optimisation.
    pub mppi_ess: f64,
    /// Inverse temperature of the latest optimisation.
    pub mppi_gamma: f64,
    /// Faults active now, joined by `+`.
    pub faults: String,
    /// The last delivered IMU sample since the previous row: body x acceleration, m/s^2 (NaN:
    /// none delivered).
    pub imu_accel_x: f64,
    /// ... and yaw rate, rad/s.
    pub imu_gyro_z: f64,
    /// The last delivered front wheel speed since the previous row, m/s (NaN: none).
    pub wheel_front: f64,
    /// Mean of the last local cost map delivered to the estimator since the previous row (NaN:
    /// none).
    pub map_mean: f64,
    /// Wheel-speed updates the particle filter applied since the previous row (0 without a
    /// filter).
    pub filter_wheel_updates: u32,
    /// Image updates the particle filter applied since the previous row (0 without a filter).
    pub filter_image_updates: u32,
    /// Surface friction under the car.
    pub friction: f64,
    /// Age of the estimate the controller uses, ms.
    pub estimate_age_ms: f64,
    /// Age of the command applied, ms.
    pub command_age_ms: f64,
    /// Age of the last cost map delivered, ms.
    pub map_age_ms: f64,
}

/// What the sensors delivered since the last trace row.
#[derive(Debug, Default, Clone, Copy)]
struct SensorTap {
    imu: Option<(f64, f64)>,
    wheel: Option<f64>,
    map_mean: Option<f64>,
    filter_wheel_updates: u32,
    filter_image_updates: u32,
}

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// How it ended.
    pub outcome: Outcome,
    /// The scores.
    pub scores: Scores,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall time, s.
    pub wall_s: f64,
    /// The trace.
    pub trace: Vec<TraceRow>,
    /// Stage timings.
    pub timer: StageTimer,
    /// Estimator errors against the truth.
    pub errors: ErrorTracker,
    /// The estimation mode.
    pub estimation: EstimationMode,
    /// Camera frames taken.
    pub frames: u64,
    /// The camera's graphics adapter, when the run had a camera.
    pub camera_adapter: Option<String>,
    /// When each fault started and ended.
    pub fault_events: Vec<crate::faults::FaultEvent>,
}

/// Where camera frames go as they are taken (for example PNG files); an error ends the run.
/// The sink also receives the true state at the frame's time (datasets pair frames with poses).
pub type FrameSink = Box<dyn FnMut(&CameraFrame, &TrueState) -> Result<(), RallyError> + Send>;

/// The estimator a scenario wires in.
enum Estimation {
    Truth(GroundTruthEstimator),
    Filter(Box<FilterEstimator>),
}

/// A closed loop built from a scenario: simulator, estimator, controller and scorer.
pub struct ClosedLoop {
    scenario: Scenario,
    sim: Simulator,
    mppi: Mppi<SingleTrack, PaperCost, GaussianSampler>,
    estimator: Estimation,
    scorer: LapScorer,
    errors: ErrorTracker,
    camera: Option<Camera>,
    frame_sink: Option<FrameSink>,
    faults: FaultState,
}

impl ClosedLoop {
    /// Builds the loop a scenario describes.
    pub fn new(scenario: &Scenario) -> Result<Self, RallyError> {
        let f = &scenario.file;
        let track = scenario.track.clone();
        let sign = track.progress_sign(scenario.direction);
        let c = track.centreline();
        let s0 = c.wrap(track.start_s() + sign * f.start.offset_m);
        let p = c.point_at(s0);
        let t = c.tangent_at(s0);
        let lateral = f.start.lateral_m * sign;
        let yaw = c.heading_at(s0)
            + if sign < 0.0 {
                std::f64::consts::PI
            } else {
                0.0
            };
        let start = Pose2 {
            x: p[0] - t[1] * lateral,
            y: p[1] + t[0] * lateral,
            yaw,
        };
        let mut sim = Simulator::new(
            track.clone(),
            f.vehicle.clone(),
            f.sim.clone(),
            start,
            f.seed,
        )
        .map_err(|error| RallyError::Sim {
            path: scenario.path.clone(),
            error,
        })?;
        if f.start.speed_mps > 0.0 {
            sim.set_forward_speed(f.start.speed_mps);
        }
        let global_map = GlobalCostMap::from_track(&track);
        let map = MapView::new(&global_map);
        let cfg = f.controller.mppi.clone();
        let cost = PaperCost::new(
            map,
            f.controller.costs.clone(),
            scenario.objective,
            cfg.horizon,
        );
        let sampler = GaussianSampler::for_config(&cfg);
        let mppi = Mppi::new(
            cfg,
            SingleTrack::new(scenario.model.clone()),
            cost,
            sampler,
            derive_seed(f.seed, "controller.mppi"),
        )
        .map_err(|error| RallyError::Controller {
            path: scenario.path.clone(),
            error,
        })?;
        let e = &f.estimation;
        let estimator = match e.mode {
            EstimationMode::GroundTruth => Estimation::Truth(GroundTruthEstimator::new(
                f.seed,
                e.position_noise_m,
                e.heading_noise_rad,
                e.velocity_noise_mps,
            )),
            EstimationMode::ParticleFilter => {
                let spec = LocalMapSpec::SMALL;
                let patch = MapPatch::new(&global_map, spec).with_window(scenario.pf_window);
                let filter = ParticleFilter::new(
                    e.particle_filter.clone(),
                    patch,
                    &track,
                    [start.x, start.y, start.yaw, f.start.speed_mps],
                    derive_seed(f.seed, "estimator.particle_filter"),
                );
                let perception = match &scenario.perception_model {
                    Some(model) => PerceptionSource::Network(Box::new(
                        OnnxPerception::load(model, spec.rows, spec.cols).map_err(|error| {
                            RallyError::Perception {
                                path: scenario.path.clone(),
                                error,
                            }
                        })?,
                    )),
                    None => PerceptionSource::Oracle(OraclePerception::new(
                        global_map.clone(),
                        spec,
                        e.perception.oracle.clone(),
                        f.seed,
                    )),
                };
                Estimation::Filter(Box::new(FilterEstimator {
                    filter,
                    perception,
                    last_imu: None,
                }))
            }
        };
        let scorer = LapScorer::new(&track, s0, sign);
        let errors = ErrorTracker::new(OutcomeRules {
            converged_m: e.converged_m,
            converged_for_s: e.converged_for_s,
            init_window_s: e.init_window_s,
            lost_width_fraction: e.lost_width_fraction,
            lost_after_s: e.lost_after_s,
            recovered_m: e.recovered_m,
            recovered_for_s: e.recovered_for_s,
        });
        let needs_camera =
            matches!(&estimator, Estimation::Filter(fe) if fe.perception.needs_camera());
        let camera = if f.output.save_frames || needs_camera {
            let c = &f.camera;
            Some(
                Camera::new(
                    &track,
                    &c.scene(f.seed),
                    &c.params(),
                    c.lighting,
                    c.effects,
                    f.seed,
                )
                .map_err(|error| RallyError::Camera {
                    path: scenario.path.clone(),
                    error,
                })?,
            )
        } else {
            None
        };
        Ok(ClosedLoop {
            scenario: scenario.clone(),
            sim,
            mppi,
            estimator,
            scorer,
            errors,
            camera,
            frame_sink: None,
            faults: FaultState::new(scenario.faults.clone(), f.seed),
        })
    }

    /// Sends every camera frame to `sink` as it is taken.
    pub fn with_frame_sink(mut self, sink: FrameSink) -> Self {
        self.frame_sink = Some(sink);
        self
    }

    /// Renders a frame if the camera is due, from the poses of the last physics steps.
    fn take_frame(
        &mut self,
        now: SimTime,
        poses: &VecDeque<ChassisPose>,
        truth: &TrueState,
        frames: &mut u64,
        timer: &mut StageTimer,
    ) -> Result<Option<CameraFrame>, RallyError> {
        let Some(camera) = &mut self.camera else {
            return Ok(None);
        };
        // Motion blur: the requested number of poses spread evenly over the exposure.
        let fx = camera.effects();
        let n = fx.motion_blur_samples.max(1);
        let span = ((fx.exposure_s / self.sim.dt()).round() as usize).min(poses.len() - 1);
        let exposure: Vec<ChassisPose> = (0..n)
            .map(|k| {
                let back = if n == 1 {
                    0
                } else {
                    span * (n - 1 - k) / (n - 1)
                };
                poses[poses.len() - 1 - back]
            })
            .collect();
        let t0 = Instant::now();
        let frame = camera.capture(now, &exposure);
        timer.add(Stage::Camera, t0.elapsed());
        let frame = frame.map_err(|error| RallyError::Camera {
            path: self.scenario.path.clone(),
            error,
        })?;
        *frames += 1;
        if let Some(sink) = &mut self.frame_sink {
            sink(&frame, truth)?;
        }
        Ok(Some(frame))
    }

    /// Runs to the end; `progress(sim_time_s, laps)` is called about ten times a simulated second.
    ///
    /// Fails only when the camera cannot render or the frame sink fails.
    pub fn run(mut self, mut progress: impl FnMut(f64, usize)) -> Result<RunResult, RallyError> {
        let f = self.scenario.file.clone();
        let wall0 = Instant::now();
        let mut timer = StageTimer::default();
        let mut imu_rate = Rate::new(200.0);
        let mut wheel_rate = Rate::new(70.0);
        let mut estimate_rate = Rate::new(f.estimation.rate_hz);
        let mut plan_rate = Rate::new(f.controller.rate_hz);
        let mut trace_rate = Rate::new(f.output.trace_hz);
        let mut progress_rate = Rate::new(10.0);
        let mut estimates: DelayLine<VehicleState> = DelayLine::new(f.estimation.latency_ms);
        let mut commands: DelayLine<(SimTime, Control)> = DelayLine::new(f.controller.latency_ms);
        let mut maps: DelayLine<(SimTime, Pose2, Vec<f32>)> = DelayLine::new(0.0);
        let direct = f.controller.planning_map == crate::scenario::PlanningMap::Direct;
        let mut direct_origin: Option<Pose2> = None;
        let mut last_map: Option<Vec<f32>> = None;
        let mut command_stamp = SimTime(0);
        let mut map_stamp: Option<SimTime> = None;
        let sign = self.scenario.track.progress_sign(self.scenario.direction);
        let mut tap = SensorTap::default();
        let mut latest_frame: Option<CameraFrame> = None;
        let dither_std = f.controller.steering_dither;
        let mut dither = 0.0;
        let mut dither_rng =
            msgs::SplitMix64::new(derive_seed(f.seed, "controller.steering_dither"));
        let mut estimate: Option<VehicleState> = None;
        let mut applied = Control::default();
        let mut stats = MppiStats::default();
        let mut trace = Vec::new();
        let limit = SimTime::from_secs_f64(self.scenario.duration_s);
        let laps = f.laps.map(|l| l as usize);
        let mut measure_rate = Rate::new(f.estimation.measurement_hz);
        let mut resample_rate = Rate::new(f.estimation.resample_hz);
        // The true state after each physics step serves the scorer and the next tick's sensors.
        let mut truth = self.sim.true_state();
        let mut camera_rate = Rate::new(f.camera.rate_hz);
        let mut frames = 0u64;
        let blur_span = (f.camera.effects.exposure_s / self.sim.dt()).round() as usize + 1;
        let mut poses: VecDeque<ChassisPose> = VecDeque::with_capacity(blur_span + 1);
        if self.camera.is_some() {
            poses.push_back(self.sim.chassis_pose());
        }
        let outcome = loop {
            let now = self.sim.time();
            // faults: start and end them, then apply what changed.
            let (lap, in_lap) = self.scorer.lap_position();
            let (instants, changed) = self.faults.update(
                now.as_secs_f64(),
                lap,
                in_lap,
                truth.state.pose,
                &self.scenario.track,
                sign,
            );
            if changed {
                if let Some(cam) = &mut self.camera {
                    cam.set_faults(&self.faults.camera);
                }
                self.sim.set_mud(self.faults.mud.clone());
                let l = self.faults.latency_ms;
                maps.set_delay_ms(l[0]);
                estimates.set_delay_ms(f.estimation.latency_ms + l[1]);
                commands.set_delay_ms(f.controller.latency_ms + l[2]);
            }
            for i in instants {
                match i {
                    FaultInstant::MoveVehicle(pose) => {
                        self.sim.relocate(pose);
                        truth = self.sim.true_state();
                    }
                    FaultInstant::ShiftEstimate(d) => {
                        if let Estimation::Filter(fe) = &mut self.estimator {
                            let shifted: Vec<[f32; 5]> = (0..fe.filter.len())
                                .map(|k| {
                                    let mut p = fe.filter.particle(k);
                                    p[0] += d[0] as f32;
                                    p[1] += d[1] as f32;
                                    p[2] += d[2] as f32;
                                    p
                                })
                                .collect();
                            fe.filter.set_particles(&shifted);
                        }
                    }
                }
            }
            // camera: a frame at the camera rate from the pose of this tick.
            if self.camera.is_some() && camera_rate.fire(now) {
                latest_frame = self.take_frame(now, &poses, &truth, &mut frames, &mut timer)?;
            }
            // sense: sensors at their rates.
            let injector = &mut self.faults.sensors;
            let (imu, wheels) = timer.time(Stage::Sense, || {
                let imu = imu_rate
                    .fire(now)
                    .then(|| self.sim.imu_sample())
                    .and_then(|s| injector.imu(s));
                let wheels = wheel_rate
                    .fire(now)
                    .then(|| self.sim.wheel_speeds())
                    .and_then(|w| injector.wheels(w));
                (imu, wheels)
            });
            if let Some(s) = &imu {
                tap.imu = Some((s.accel[0], s.gyro[2]));
            }
            if let Some(w) = &wheels {
                tap.wheel = Some(w.front_mean());
            }
            // perceive: a camera frame becomes a local cost map.
            let measure_due = measure_rate.fire(now);
            let mut network = false;
            let perceived = match &mut self.estimator {
                Estimation::Filter(fe) if measure_due => {
                    network = fe.perception.needs_camera();
                    // A network sees each camera frame once.
                    let image = if network { latest_frame.take() } else { None };
                    timer
                        .time(Stage::Perceive, || {
                            fe.perception.perceive(&truth, image.as_ref())
                        })
                        .map_err(|error| RallyError::Perception {
                            path: self.scenario.path.clone(),
                            error,
                        })?
                }
                _ => None,
            };
            // Camera faults as oracle perception sees them: a blacked-out camera gives no map,
            // a frozen one the last map again (a network sees the faulty frames themselves);
            // then corruption and the perception latency.
            if measure_due {
                let delivered = if !network && self.faults.blackout() {
                    None
                } else if !network && self.faults.frozen() && last_map.is_some() {
                    last_map.clone()
                } else {
                    perceived.map(|mut m| {
                        self.faults
                            .corrupt_map(&mut m, tracks::LocalMapSpec::SMALL.cols);
                        m
                    })
                };
                if let Some(m) = delivered {
                    last_map = Some(m.clone());
                    maps.push(now, (now, truth.state.pose, m));
                }
            }
            let map = maps.pop_latest(now).map(|(stamp, origin, m)| {
                if direct {
                    // Direct mode: plan on this map, in the car's frame at the frame's time.
                    let local = super::egocentric_map(&m, &tracks::LocalMapSpec::SMALL);
                    self.mppi.cost_mut().set_map(MapView::new(&local));
                    direct_origin = Some(origin);
                }
                map_stamp = Some(stamp);
                tap.map_mean = Some(m.iter().sum::<f32>() as f64 / m.len().max(1) as f64);
                m
            });
            // estimate
            let errors = &mut self.errors;
            let track = &self.scenario.track;
            let estimate_due = estimate_rate.fire(now);
            let produced = timer.time(Stage::Estimate, || match &mut self.estimator {
                Estimation::Truth(gt) => estimate_due.then(|| gt.estimate(&truth)),
                Estimation::Filter(fe) => {
                    if let Some(imu) = &imu {
                        fe.on_imu(imu);
                    }
                    // Counted by the filter itself: what it applied, not what it was given.
                    let before = fe.filter.update_counts();
                    if let Some(w) = &wheels {
                        fe.on_wheels(w);
                    }
                    if let Some(m) = &map {
                        fe.on_map(m);
                    }
                    let after = fe.filter.update_counts();
                    tap.filter_wheel_updates += (after.wheels - before.wheels) as u32;
                    tap.filter_image_updates += (after.images - before.images) as u32;
                    // The estimate is the weighted mean before resampling: resampling adds noise
                    // and leaves uniform weights, not information.
                    if resample_rate.fire(now) {
                        fe.filter.resample();
                    }
                    estimate_due.then(|| fe.estimate(&truth))
                }
            });
            // Scoring the estimate is the harness's work, outside the estimator's timer.
            if let Some(e) = produced {
                let p = truth.state.pose;
                // The verdict's terms are the track's: its width here, and whether the estimate
                // is on its surface while the car is.
                let c = track.centreline();
                let width = |s: f64| c.width_at(s);
                let on = c.project([e.pose.x, e.pose.y]);
                errors.record(
                    now.as_secs_f64(),
                    truth.s,
                    [e.pose.x, e.pose.y, e.pose.yaw],
                    [p.x, p.y, p.yaw],
                    TrackContext {
                        width_m: width(truth.s),
                        estimate_on_track: on.lateral.abs() <= 0.5 * width(on.s),
                        truth_on_track: truth.lateral.abs() <= 0.5 * width(truth.s),
                    },
                );
                estimates.push(now, e);
            }
            if let Some(e) = estimates.pop_latest(now) {
                estimate = Some(e);
            }
            // plan
            if plan_rate.fire(now) {
                // Direct mode plans from the true velocities and the true motion since the
                // frame (as the paper did); otherwise from the estimate on the schematic map.
                let from = if direct {
                    direct_origin.map(|o| VehicleState {
                        pose: super::relative_pose(o, truth.state.pose),
                        ..truth.state
                    })
                } else {
                    estimate
                };
                if let Some(e) = from {
                    let (u, s) =
                        timer.time(Stage::Plan, || self.mppi.compute(&ModelState::from(&e)));
                    stats = s;
                    commands.push(
                        now,
                        (
                            now,
                            Control {
                                steering: u.steering as f64,
                                throttle: u.throttle as f64,
                            },
                        ),
                    );
                }
            }
            // actuate
            timer.time(Stage::Actuate, || {
                if let Some((stamp, c)) = commands.pop_latest(now) {
                    applied = c;
                    command_stamp = stamp;
                }
            });
            if dither_std > 0.0 {
                // A slowly wandering steering offset (Ornstein-Uhlenbeck, 1 s time constant):
                // off-centre driving for data collection.
                let dt = self.sim.dt();
                dither += -dither * dt + dither_std * (2.0 * dt).sqrt() * dither_rng.next_normal();
                applied.steering = (applied.steering + dither).clamp(-1.0, 1.0);
            }
            // physics
            let crashes = timer.time(Stage::Physics, || self.sim.step(applied));
            // score
            let t = self.sim.time();
            truth = self.sim.true_state();
            if self.camera.is_some() {
                if poses.len() >= blur_span {
                    poses.pop_front();
                }
                poses.push_back(self.sim.chassis_pose());
            }
            let crashed = timer.time(Stage::Score, || {
                self.scorer.update(t.as_secs_f64(), &truth);
                let any = !crashes.is_empty();
                for c in crashes {
                    self.scorer.crash(c);
                }
                if f.output.trace && trace_rate.fire(t) {
                    let mut row = trace_row(
                        t,
                        &truth,
                        &applied,
                        estimate.as_ref(),
                        self.scorer.laps(),
                        &stats,
                    );
                    let age = |s: SimTime| (t.0.saturating_sub(s.0)) as f64 * 1e-6;
                    row.faults = self.faults.timeline.active_names();
                    row.imu_accel_x = tap.imu.map_or(f64::NAN, |v| v.0);
                    row.imu_gyro_z = tap.imu.map_or(f64::NAN, |v| v.1);
                    row.wheel_front = tap.wheel.unwrap_or(f64::NAN);
                    row.map_mean = tap.map_mean.unwrap_or(f64::NAN);
                    row.filter_wheel_updates = tap.filter_wheel_updates;
                    row.filter_image_updates = tap.filter_image_updates;
                    row.friction = self.sim.friction_under_car();
                    row.estimate_age_ms = estimate.map_or(f64::NAN, |e| age(e.stamp));
                    row.command_age_ms = age(command_stamp);
                    row.map_age_ms = map_stamp.map_or(f64::NAN, age);
                    tap = SensorTap::default();
                    trace.push(row);
                }
                any
            });
            if progress_rate.fire(t) {
                progress(t.as_secs_f64(), self.scorer.laps());
            }
            if crashed && f.crash_policy == CrashPolicy::End {
                break Outcome::Crashed;
            }
            if laps.is_some_and(|l| self.scorer.laps() >= l) {
                break Outcome::Completed;
            }
            if t >= limit {
                break if laps.is_some() {
                    Outcome::TimedOut
                } else {
                    Outcome::Completed
                };
            }
        };
        Ok(RunResult {
            outcome,
            scores: self.scorer.scores(),
            sim_time_s: self.sim.time().as_secs_f64(),
            wall_s: wall0.elapsed().as_secs_f64(),
            trace,
            timer,
            errors: self.errors,
            estimation: f.estimation.mode,
            frames,
            camera_adapter: self
                .camera
                .as_ref()
                .map(|c| c.renderer().adapter().to_string()),
            fault_events: self.faults.timeline.events().to_vec(),
        })
    }
}

fn trace_row(
    t: SimTime,
    truth: &TrueState,
    applied: &Control,
    estimate: Option<&VehicleState>,
    lap: usize,
    stats: &MppiStats,
) -> TraceRow {
    let s = &truth.state;
    TraceRow {
        t: t.as_secs_f64(),
        x: s.pose.x,
        y: s.pose.y,
        yaw: s.pose.yaw,
        vx: s.vx,
        vy: s.vy,
        speed: s.speed(),
        yaw_rate: s.yaw_rate,
        slip_deg: s.body_slip().to_degrees(),
        roll_deg: s.roll.to_degrees(),
        s: truth.s,
        lateral: truth.lateral,
        lap,
        steering: applied.steering,
        throttle: applied.throttle,
        est_x: estimate.map(|e| e.pose.x),
        est_y: estimate.map(|e| e.pose.y),
        est_yaw: estimate.map(|e| e.pose.yaw),
        rear_wheel_speed: 0.5 * (truth.wheel_surface_speed[2] + truth.wheel_surface_speed[3]),
        mppi_min_cost: stats.min_cost as f64,
        mppi_ess: stats.effective_samples as f64,
        mppi_gamma: stats.gamma as f64,
        faults: String::new(),
        imu_accel_x: f64::NAN,
        imu_gyro_z: f64::NAN,
        wheel_front: f64::NAN,
        map_mean: f64::NAN,
        filter_wheel_updates: 0,
        filter_image_updates: 0,
        friction: f64::NAN,
        estimate_age_ms: f64::NAN,
        command_age_ms: f64::NAN,
        map_age_ms: f64::NAN,
    }
}
