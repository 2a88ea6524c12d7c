use super::fault_state::Instant as FaultInstant;
use super::{
    score_estimate, Arrival, Controller, DelayLine, DeliveredMap, EstimateTruth, EstimatorTick,
    FaultState, FilterEstimator, GroundTruthEstimator, MapDelivery, MapScorer, PerceiveJob,
    PipelinedStage, PlanJob, PlannerTask, Rate, Stage, StageTimer, VisionJob, VisionTask,
};
use crate::perception::{OraclePerception, PerceptionSource};
use crate::record::{RecordFigures, Recorder};
use crate::scenario::{CrashPolicy, EstimationMode, Scenario};
use crate::scoring::{LapScorer, Scores};
use crate::scoring_errors::{ErrorTracker, OutcomeRules};
use crate::RallyError;
use msgs::{derive_seed, CameraFrame, Control, Pose2, SimTime, VehicleState};
use serde::Serialize;
use sim::camera::{Camera, ChassisPose};
use sim::{Simulator, TrueState};
use stack::cost::MapView;
use stack::perception::OnnxPerception;
use stack::pf::{MapPatch, ParticleFilter, WheelContext};
use stack::{GaussianSampler, ImuForward, ModelState, Mppi, MppiStats, PaperCost};
use std::collections::VecDeque;
use std::sync::Arc;
use std::time::{Duration, Instant};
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
    /// The car stood still with laps to drive (`stall:`) and the crash policy ended the run.
    Stalled,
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
    /// Threads of the run's parallel work.
    pub threads: usize,
    /// Whether MPPI and the camera and perception ran on their own threads.
    pub pipelined: bool,
    /// The recording's figures, when the run was recorded.
    pub record: Option<RecordFigures>,
    /// Every stall.
    pub stalls: Vec<crate::scoring_stall::StallEvent>,
    /// Every recovery from a standstill across the track.
    pub recoveries: Vec<super::RecoveryEvent>,
    /// The particle filter's update counts at the end (none: another estimator).
    pub filter_updates: Option<stack::pf::UpdateCounts>,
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
    mppi: Option<Controller>,
    estimator: Estimation,
    perception: Option<PerceptionSource>,
    scorer: LapScorer,
    errors: ErrorTracker,
    camera: Option<Camera>,
    frame_sink: Option<FrameSink>,
    faults: FaultState,
    threads: Option<usize>,
    delivery: MapDelivery,
    global_map: GlobalCostMap,
    record: Option<std::path::PathBuf>,
}

impl ClosedLoop {
    /// Builds the loop a scenario describes.
    pub fn new(scenario: &Scenario) -> Result<Self, RallyError> {
        let f = &scenario.file;
        let track = scenario.track.clone();
        let (start, s0, sign) = start_pose(scenario);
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
            scenario.model.clone(),
            cost,
            sampler,
            derive_seed(f.seed, "controller.mppi"),
        )
        .map_err(|error| RallyError::Controller {
            path: scenario.path.clone(),
            error,
        })?;
        let e = &f.estimation;
        let (estimator, perception) = match e.mode {
            EstimationMode::GroundTruth => (
                Estimation::Truth(GroundTruthEstimator::new(
                    f.seed,
                    e.position_noise_m,
                    e.heading_noise_rad,
                    e.velocity_noise_mps,
                )),
                None,
            ),
            EstimationMode::ParticleFilter => {
                let (filter, perception) = filter_stack(scenario, &global_map, start)?;
                (Estimation::Filter(Box::new(filter)), Some(perception))
            }
        };
        let scorer = LapScorer::new(&track, s0, sign);
        let errors = ErrorTracker::new(OutcomeRules::of(e));
        let needs_camera = perception.as_ref().is_some_and(|p| p.needs_camera());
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
            mppi: Some(mppi),
            estimator,
            perception,
            scorer,
            errors,
            camera,
            frame_sink: None,
            threads: None,
            faults: FaultState::new(scenario.faults.clone(), f.seed),
            delivery: MapDelivery::new(e.image_guard.clone(), f.seed, LocalMapSpec::SMALL.cols),
            global_map,
            record: None,
        })
    }

    /// Runs the filter's and the controller's parallel work on `threads` threads each (default:
    /// [`run_threads`](super::run_threads)). Results never depend on it.
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = Some(threads.max(1));
        self
    }

    /// Declares that `jobs` runs share the machine (a suite, a sweep, the seeds of `rally run`):
    /// the run takes its share of the cores ([`threads_per_run`](super::threads_per_run)).
    /// Results never depend on it.
    pub fn sharing_the_machine(mut self, jobs: usize) -> Self {
        self.threads = Some(super::threads_per_run(jobs));
        self
    }

    /// Records the run into the MCAP file `path` (see [`crate::record`]); its figures come back
    /// in [`RunResult::record`]. Results never depend on it.
    pub fn with_recording(mut self, path: impl Into<std::path::PathBuf>) -> Self {
        self.record = Some(path.into());
        self
    }

    /// Sends every camera frame to `sink` as it is taken.
    pub fn with_frame_sink(mut self, sink: FrameSink) -> Self {
        self.frame_sink = Some(sink);
        self
    }

    /// Runs to the end; `progress(sim_time_s, laps)` is called about ten times a simulated second.
    ///
    /// Fails only when the camera cannot render, perception fails or the frame sink fails.
    pub fn run(mut self, mut progress: impl FnMut(f64, usize)) -> Result<RunResult, RallyError> {
        let f = self.scenario.file.clone();
        let wall0 = Instant::now();
        let mut timer = StageTimer::default();
        // This run's own thread pools, one for the controller's rollouts and one for the
        // filter's image update, holding nothing of another run of a suite or a sweep, so the
        // compute figures are this run's. Two pools, not one: in the pipelined loop the
        // filter's update, handed to a pool the planner's rollouts already fill, waited behind
        // the whole optimisation (a pool's workers finish their own queues before they take
        // work from outside), and the loop's thread with it, so the next optimisation started
        // late and both cores sat idle for part of every plan period. With a pool each, the
        // operating system shares the cores between the two as they run.
        let threads = self.threads.unwrap_or_else(super::run_threads);
        let new_pool = |name: &'static str| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .thread_name(move |i| format!("rally-{name}-{i}"))
                .build()
                .map_err(|e| RallyError::Threads(e.to_string()))
        };
        let plan_pool = Arc::new(new_pool("plan")?);
        let filter_pool = Arc::new(new_pool("filter")?);
        let pipelined = f.execution.pipelined;
        let mut recorder = match &self.record {
            Some(path) => Some(Recorder::create(path, &self.scenario)?),
            None => None,
        };
        let recording = recorder.is_some();
        let camera_adapter = self
            .camera
            .as_ref()
            .map(|c| c.renderer().adapter().to_string());
        let has_camera = self.camera.is_some();
        let exposure_of = self.camera.as_ref().map(|c| {
            let fx = *c.effects();
            (fx.motion_blur_samples, fx.exposure_s)
        });
        let mut vision_task = VisionTask::new(
            self.camera.take(),
            self.perception.take(),
            self.frame_sink.take(),
            self.scenario.path.clone(),
            f.estimation.image_guard.enabled,
            recording,
        );
        if let Estimation::Filter(fe) = &self.estimator {
            // The filter's image update is scored on the vision stage as soon as each map
            // exists; the loop's thread only maps the sums to the particles when it falls due.
            vision_task = vision_task.with_scorer(MapScorer {
                patch: fe.filter.patch().clone(),
                pool: filter_pool.clone(),
            });
        }
        let mut vision = PipelinedStage::new(vision_task, pipelined, "rally-vision");
        let mut planner = PipelinedStage::new(
            {
                let mut task =
                    PlannerTask::new(self.mppi.take().expect("a loop runs once"), plan_pool);
                if f.controller.feedback.enabled {
                    task = task.with_feedback(f.controller.feedback.clone());
                }
                if f.controller.recovery.enabled
                    && f.controller.planning_map == crate::scenario::PlanningMap::Global
                {
                    let (_, _, sign) = start_pose(&self.scenario);
                    task = task.with_recovery(super::Recovery::new(
                        f.controller.recovery.clone(),
                        self.scenario.track.clone(),
                        sign,
                    ));
                }
                // A recording draws the plan and 8 rollouts every 5th optimisation (10 Hz).
                if recording {
                    task.with_previews(5, 8)
                } else {
                    task
                }
            },
            pipelined,
            "rally-planner",
        );
        let latency = f.latency.clone();
        let guard = f.estimation.image_guard.clone();
        let max_steer_rad = f.vehicle.steering.max_angle_deg.to_radians();
        let mut imu_rate = Rate::new(200.0);
        let mut wheel_rate = Rate::new(super::WHEEL_HZ);
        // What a recording samples: the truth and the frame tree at 50 Hz, the cloud at 10 Hz.
        let mut record_truth_rate = Rate::new(50.0);
        let mut record_cloud_rate = Rate::new(10.0);
        let mut laps_seen = 0usize;
        let mut stall = crate::scoring_stall::StallDetector::new(
            f.stall.clone(),
            self.scenario.track.centreline().length(),
            self.scenario.track.progress_sign(self.scenario.direction),
        );
        let mut stalls = Vec::new();
        let mut recoveries: Vec<super::RecoveryEvent> = Vec::new();
        let mut estimate_rate = Rate::new(f.estimation.rate_hz);
        let mut plan_rate = Rate::new(f.controller.rate_hz);
        let mut trace_rate = Rate::new(f.output.trace_hz);
        let mut progress_rate = Rate::new(10.0);
        let mut estimates: DelayLine<VehicleState> = DelayLine::new(latency.estimation_ms);
        // Added latency from faults, ms: perception, estimation, controller.
        let mut added = [0.0f64; 3];
        let direct = f.controller.planning_map == crate::scenario::PlanningMap::Direct;
        let mut direct_origin: Option<Pose2> = None;
        let mut direct_map: Option<tracks::GlobalCostMap> = None;
        let mut command_stamp = SimTime(0);
        let mut map_stamp: Option<SimTime> = None;
        let sign = self.scenario.track.progress_sign(self.scenario.direction);
        let mut tap = SensorTap::default();
        let dither_std = f.controller.steering_dither;
        let mut dither = 0.0;
        let mut dither_rng =
            msgs::SplitMix64::new(derive_seed(f.seed, "controller.steering_dither"));
        let mut estimate: Option<VehicleState> = None;
        let mut imu_forward = ImuForward::new(400);
        let mut applied = Control::default();
        // The plan being tracked (where it starts, and the plan) and whether a new estimate or
        // plan came this tick.
        let mut tracking: Option<(SimTime, stack::TrackingPlan)> = None;
        let mut track_now = false;
        let mut stats = MppiStats::default();
        let mut trace = Vec::new();
        let limit = SimTime::from_secs_f64(self.scenario.duration_s);
        let laps = f.laps.map(|l| l as usize);
        let mut measure_rate = Rate::new(f.estimation.measurement_hz);
        let mut resample_rate = Rate::new(f.estimation.resample_hz);
        let mut measurements = 0u64;
        let mut camera_faults: Option<Vec<sim::camera::CameraFault>> = None;
        // The true state after each physics step serves the scorer and the next tick's sensors.
        let mut truth = self.sim.true_state();
        let mut camera_rate = Rate::new(f.camera.rate_hz);
        let blur_span = (f.camera.effects.exposure_s / self.sim.dt()).round() as usize + 1;
        let mut poses: VecDeque<ChassisPose> = VecDeque::with_capacity(blur_span + 1);
        if has_camera {
            poses.push_back(self.sim.chassis_pose());
        }
        let outcome = loop {
            let now = self.sim.time();
            let mut tick = EstimatorTick {
                t: now,
                ..EstimatorTick::default()
            };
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
                if let Some(r) = &mut recorder {
                    r.faults(self.faults.timeline.events());
                }
                if has_camera {
                    camera_faults = Some(self.faults.camera.clone());
                }
                self.sim.set_mud(self.faults.mud.clone());
                added = self.faults.latency_ms;
                estimates.set_delay_ms(latency.estimation_ms + added[1]);
            }
            for i in instants {
                match i {
                    FaultInstant::MoveVehicle(pose) => {
                        self.sim.relocate(pose);
                        truth = self.sim.true_state();
                    }
                    // Applied with the rest of the tick's inputs (nothing reads the filter
                    // before).
                    FaultInstant::ShiftEstimate(d) => tick.shifts.push(d),
                }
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
            if let Some(r) = &mut recorder {
                timer.time(Stage::Record, || {
                    r.sensors(now, imu.as_ref(), wheels.as_ref())
                });
            }
            if let Some(s) = &imu {
                tap.imu = Some((s.accel[0], s.gyro[2]));
                imu_forward.push(*s);
            }
            if let Some(w) = &wheels {
                tap.wheel = Some(w.front_mean());
            }
            // camera and perception: a frame at the camera rate from the poses of this tick, a
            // measurement at the filter's rate; their map is due after the camera's and the
            // perception's latency and is scored at this tick's particle poses.
            let render_due = has_camera && camera_rate.fire(now);
            let measure_due =
                matches!(self.estimator, Estimation::Filter(_)) && measure_rate.fire(now);
            let marked = measure_due.then(|| {
                measurements += 1;
                measurements
            });
            // The estimator's inputs up to the frame's mark (`apply_until_mark`): the particles'
            // poses now, at which the frame's map is scored. The estimator's work of this tick
            // is booked as one call: this part, the image term's sums the vision stage scored of
            // a map arriving now (on its thread, beside the loop), and the rest below.
            let mut estimate_wall = Duration::ZERO;
            let mut frame_poses = None;
            if let Estimation::Filter(fe) = &mut self.estimator {
                tick.imu = imu;
                tick.mark = marked;
                let t0 = Instant::now();
                frame_poses = fe.apply_until_mark(&tick);
                estimate_wall += t0.elapsed();
            }
            if render_due || measure_due {
                let render = render_due.then(|| {
                    let (n, exposure_s) = exposure_of.expect("a camera");
                    (exposure(&poses, n, exposure_s, self.sim.dt()), truth)
                });
                let perceive = marked.map(|id| PerceiveJob {
                    id,
                    truth,
                    faults: self.faults.map_faults(),
                    poses: frame_poses.take(),
                });
                // A frame no measurement reads (saved frames only) is due when the camera's
                // latency has passed.
                let due = if perceive.is_some() {
                    now.after_ms(latency.camera_ms + latency.perception_ms + added[0])
                } else {
                    now.after_ms(latency.camera_ms)
                };
                vision.submit(
                    due,
                    VisionJob {
                        t: now,
                        camera_faults: if render_due {
                            camera_faults.take()
                        } else {
                            None
                        },
                        render,
                        perceive,
                    },
                );
            }
            // The maps due now, with the faults of their frames' time: a blacked-out camera
            // gives oracle perception no map, a frozen one the last map again (a network sees
            // the faulty frames themselves); then corruption.
            let mut map: Option<(u64, Vec<f32>)> = None;
            let mut scored = None;
            for out in vision.take_due(now) {
                let out = out?;
                if let Some(d) = out.camera_wall {
                    timer.add(Stage::Camera, d);
                }
                if let Some(d) = out.perceive_wall {
                    timer.add(Stage::Perceive, d);
                }
                if let Some(d) = out.score_wall {
                    estimate_wall += d;
                }
                if let (Some(r), Some(frame)) = (&mut recorder, &out.frame) {
                    timer.time(Stage::Record, || r.frame(frame))?;
                }
                let Some(m) = out.measurement else {
                    continue;
                };
                tick.arrived.push(Arrival {
                    id: m.id,
                    frame: m.frame_stamp,
                    pose: m.pose,
                    faults: m.faults.clone(),
                });
                if let Some(delivered) = self.delivery.deliver(&m, out.network) {
                    let m_map = delivered.map;
                    if direct {
                        // Direct mode: plan on this map, in the car's frame at the frame's time.
                        direct_map =
                            Some(super::egocentric_map(&m_map, &tracks::LocalMapSpec::SMALL));
                        direct_origin = Some(m.pose);
                    }
                    if let Some(r) = &mut recorder {
                        let p = m.pose;
                        let global_map = &self.global_map;
                        timer.time(Stage::Record, || {
                            let truth_map =
                                global_map.local_slice(&LocalMapSpec::SMALL, [p.x, p.y, p.yaw]);
                            r.maps(now, p, &m_map, &truth_map)
                        });
                    }
                    map_stamp = Some(out.t);
                    tap.map_mean =
                        Some(m_map.iter().sum::<f32>() as f64 / m_map.len().max(1) as f64);
                    // The sums scored on the vision stage hold only for the map they were
                    // scored of.
                    scored = m.scored.filter(|_| delivered.as_made);
                    map = Some((m.id, m_map));
                }
            }
            // estimate
            let errors = &mut self.errors;
            let track = &self.scenario.track;
            let estimate_due = estimate_rate.fire(now);
            let t0 = Instant::now();
            let produced = match &mut self.estimator {
                Estimation::Truth(gt) => estimate_due.then(|| gt.estimate(&truth)),
                Estimation::Filter(fe) => {
                    // The steering as the servo reports it and the brakes as commanded over
                    // the step the wheels were read in: what the car itself knows.
                    tick.wheel_context = wheels.as_ref().map(|_| WheelContext {
                        steering_rad: (truth.state.steering * max_steer_rad) as f32,
                        braking: applied.throttle < 0.0,
                    });
                    tick.wheels = wheels;
                    tick.resample = resample_rate.fire(now);
                    tick.estimate = estimate_due.then(|| EstimateTruth::of(&truth));
                    // Counted by the filter itself: what it applied, not what it was given.
                    let before = fe.filter.update_counts();
                    let limit = guard.enabled.then_some(guard.max_best_difference as f32);
                    let map = map.as_ref().map(|(id, m)| DeliveredMap {
                        id: *id,
                        map: m.as_slice(),
                        scored: scored.as_ref(),
                    });
                    let e = fe.apply_rest(&tick, map, limit, &filter_pool);
                    let after = fe.filter.update_counts();
                    tap.filter_wheel_updates += (after.wheels - before.wheels) as u32;
                    tap.filter_image_updates += (after.images - before.images) as u32;
                    e
                }
            };
            timer.add(Stage::Estimate, estimate_wall + t0.elapsed());
            if let (Some(r), Estimation::Filter(fe)) = (&mut recorder, &self.estimator) {
                timer.time(Stage::Record, || {
                    if !tick.is_empty() {
                        tick.produced = produced;
                        r.tick(&tick);
                    }
                    if record_cloud_rate.fire(now) {
                        r.particles(now, &fe.filter);
                    }
                });
            }
            // Scoring the estimate is the harness's work, outside the estimator's timer.
            if let Some(e) = produced {
                score_estimate(
                    errors,
                    track,
                    now.as_secs_f64(),
                    &EstimateTruth::of(&truth),
                    &e,
                );
                if let Some(r) = &mut recorder {
                    timer.time(Stage::Record, || r.estimate(now, &e));
                }
                estimates.push(now, e);
            }
            if let Some(e) = estimates.pop_latest(now) {
                estimate = Some(e);
                track_now = true;
            }
            // plan: from the newest state, carried forward with the IMU to when the command
            // takes effect (the paper's lesson A); the command is due after MPPI's latency.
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
                    let effect = now.after_ms(latency.controller_ms + added[2]);
                    imu_forward.forget_before(e.stamp);
                    let state = if f.controller.predict_to_effect {
                        imu_forward.predict(&e, effect)
                    } else {
                        e
                    };
                    planner.submit(
                        effect,
                        PlanJob {
                            stamp: now,
                            effect,
                            state: ModelState::from(&state),
                            direct_map: direct_map.take(),
                        },
                    );
                }
            }
            // actuate: the newest command due.
            for out in planner.take_due(now) {
                timer.add(Stage::Plan, out.wall);
                if let (Some(r), Some(p)) = (&mut recorder, &out.preview) {
                    timer.time(Stage::Record, || r.plan(now, p));
                }
                match out.recovery {
                    Some(super::RecoveryChange::Started(e)) => recoveries.push(e),
                    Some(super::RecoveryChange::Ended(t)) => {
                        if let Some(last) = recoveries.last_mut() {
                            last.end_s = Some(t);
                        }
                    }
                    None => {}
                }
                applied = out.control;
                stats = out.stats;
                command_stamp = out.stamp;
                if let Some(plan) = out.tracking {
                    tracking = Some((out.effect, plan));
                    track_now = true;
                }
            }
            // Between optimisations, the plan tracked with its gains from each fresher estimate,
            // carried forward with the IMU to now (the paper's lesson C).
            if let (true, Some((start, plan)), Some(e)) = (track_now, &tracking, &estimate) {
                let state = ModelState::from(&imu_forward.predict(e, now));
                let elapsed = SimTime(now.0.saturating_sub(start.0)).as_secs_f64() as f32;
                let u = plan.command(elapsed, &state);
                applied = Control {
                    steering: u.steering as f64,
                    throttle: u.throttle as f64,
                };
            }
            track_now = false;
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
            if has_camera {
                if poses.len() >= blur_span {
                    poses.pop_front();
                }
                poses.push_back(self.sim.chassis_pose());
            }
            let crashed = timer.time(Stage::Score, || {
                self.scorer.update(t.as_secs_f64(), &truth);
                let any = !crashes.is_empty();
                for c in crashes {
                    if let Some(r) = &mut recorder {
                        r.crash(&c);
                    }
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
                    if let Some(r) = &mut recorder {
                        r.trace(&row);
                    }
                    trace.push(row);
                }
                any
            });
            if let Some(r) = &mut recorder {
                let laps = self.scorer.laps();
                timer.time(Stage::Record, || {
                    if record_truth_rate.fire(t) {
                        r.truth(t, &truth);
                    }
                    if laps > laps_seen {
                        laps_seen = laps;
                        r.lap(t, laps_seen);
                    }
                    r.advance(t);
                });
            }
            if progress_rate.fire(t) {
                progress(t.as_secs_f64(), self.scorer.laps());
            }
            if crashed && f.crash_policy == CrashPolicy::End {
                break Outcome::Crashed;
            }
            // A standstill with laps still to drive, whatever the commands.
            let laps_remain = laps.is_none_or(|l| self.scorer.laps() < l);
            if let Some(e) = stall
                .update(t.as_secs_f64(), &truth, &applied)
                .filter(|_| laps_remain)
            {
                if let Some(r) = &mut recorder {
                    r.stall(&e);
                }
                stalls.push(e);
                if f.crash_policy == CrashPolicy::End {
                    break Outcome::Stalled;
                }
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
        // The work in flight when the run ended is done and dropped.
        drop(planner.finish());
        let frames = vision.finish().frames();
        let fault_events = self.faults.timeline.events().to_vec();
        let sim_time_s = self.sim.time().as_secs_f64();
        let record = match recorder {
            Some(mut r) => {
                r.faults(&fault_events);
                Some(r.finish(outcome, sim_time_s)?)
            }
            None => None,
        };
        Ok(RunResult {
            outcome,
            scores: self.scorer.scores(),
            sim_time_s,
            wall_s: wall0.elapsed().as_secs_f64(),
            trace,
            timer,
            errors: self.errors,
            estimation: f.estimation.mode,
            frames,
            camera_adapter,
            fault_events,
            threads,
            pipelined,
            record,
            stalls,
            recoveries,
            filter_updates: match &self.estimator {
                Estimation::Filter(fe) => Some(fe.filter.update_counts()),
                Estimation::Truth(_) => None,
            },
        })
    }
}

/// Where a scenario's car starts: its pose, its track progress and the sign of progress in its
/// driving direction.
pub(crate) fn start_pose(scenario: &Scenario) -> (Pose2, f64, f64) {
    let f = &scenario.file;
    let track = &scenario.track;
    let sign = track.progress_sign(scenario.direction);
    let c = track.centreline();
    let s0 = c.wrap(track.start_s() + sign * f.start.offset_m);
    let p = c.point_at(s0);
    let t = c.tangent_at(s0);
    let lateral = f.start.lateral_at(c.width_at(s0) / 2.0) * sign;
    let yaw = c.heading_at(s0)
        + if sign < 0.0 {
            std::f64::consts::PI
        } else {
            0.0
        }
        + f.start.heading_deg.to_radians();
    let start = Pose2 {
        x: p[0] - t[1] * lateral,
        y: p[1] + t[0] * lateral,
        yaw,
    };
    (start, s0, sign)
}

/// The particle filter a scenario wires in, initialised at `start`, and its perception source
/// (the closed loop and replay build them alike).
pub(crate) fn filter_stack(
    scenario: &Scenario,
    global_map: &GlobalCostMap,
    start: Pose2,
) -> Result<(FilterEstimator, PerceptionSource), RallyError> {
    let f = &scenario.file;
    let e = &f.estimation;
    let spec = LocalMapSpec::SMALL;
    let patch = MapPatch::new(global_map, spec).with_window(scenario.pf_window);
    let filter = ParticleFilter::new(
        e.particle_filter.clone(),
        patch,
        &scenario.track,
        [start.x, start.y, start.yaw, f.start.speed_mps],
        derive_seed(f.seed, "estimator.particle_filter"),
    )
    .with_front_axle(f.vehicle.chassis.cg_to_front as f32);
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
    Ok((
        FilterEstimator {
            filter,
            last_imu: None,
        },
        perception,
    ))
}

/// The chassis poses a frame taken now is exposed over: `samples` poses spread evenly over
/// `exposure_s`, oldest first, from the poses of the last physics steps of `dt` seconds.
fn exposure(
    poses: &VecDeque<ChassisPose>,
    samples: usize,
    exposure_s: f64,
    dt: f64,
) -> Vec<ChassisPose> {
    let n = samples.max(1);
    let span = ((exposure_s / dt).round() as usize).min(poses.len() - 1);
    (0..n)
        .map(|k| {
            let back = if n == 1 {
                0
            } else {
                span * (n - 1 - k) / (n - 1)
            };
            poses[poses.len() - 1 - back]
        })
        .collect()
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
