use crate::crash::{CrashDetector, CrashInputs};
use crate::vehicle::{Vehicle, WHEELS};
use crate::world::{TrackWorld, TAG_BARRIER};
use crate::{CrashEvent, ImuModel, ImuParams, VehicleParams};
use msgs::{derive_seed, Control, ImuSample, Pose2, SimTime, VehicleState, WheelSpeeds};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use tracks::Track;

/// Gravity, m/s^2.
const G: f64 = 9.81;

/// Settings of the simulator that are not the car's physics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Physics rate, Hz.
    pub physics_hz: f64,
    /// Wheel-spin substeps per physics step.
    pub wheel_substeps: usize,
    /// The IMU's error model.
    pub imu: ImuParams,
    /// White noise on each wheel speed, m/s.
    pub wheel_speed_noise: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            physics_hz: 400.0,
            wheel_substeps: 8,
            imu: ImuParams::default(),
            wheel_speed_noise: 0.02,
        }
    }
}

/// Why a simulator could not be built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A configuration value is out of range.
    #[error("simulator setting `{field}`: {message}")]
    Config {
        /// The field.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
}

/// The true state of the car, for scoring and for the oracle sources of later stages.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct TrueState {
    /// The planar state as the stack would see it.
    pub state: VehicleState,
    /// Height of the centre of mass, m.
    pub z: f64,
    /// Pitch, rad (positive nose down).
    pub pitch: f64,
    /// Track progress, m.
    pub s: f64,
    /// Lateral offset from the centreline, m (positive left of the forward direction).
    pub lateral: f64,
    /// Wheel spin as surface speed omega * r, m/s (FL, FR, RL, RR).
    pub wheel_surface_speed: [f64; 4],
    /// Normal load on each wheel, N.
    pub wheel_load: [f64; 4],
    /// Slip angle of each tyre, rad (FL, FR, RL, RR).
    pub wheel_slip_angle: [f64; 4],
    /// World z of the body's up axis (1 upright, below 0.3 rolled over).
    pub up_z: f64,
}

/// The vehicle simulator: world, car, sensors and crash detection, stepped at a fixed rate.
pub struct Simulator {
    track: Arc<Track>,
    world: TrackWorld,
    vehicle: Vehicle,
    config: SimConfig,
    dt: f64,
    tick: u64,
    imu: ImuModel,
    wheel_rng: ChaCha8Rng,
    last_linvel: Vector,
    crash: CrashDetector,
    last_control: Control,
    mud: Vec<MudPatch>,
}

/// A stretch of track whose friction a scenario changed while the run goes (mud, water).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MudPatch {
    /// Start of the stretch, track progress in m (the track's own `s`).
    pub from_s: f64,
    /// End of the stretch, m; a stretch may wrap past the start line.
    pub to_s: f64,
    /// Friction on it.
    pub friction: f64,
}

/// The friction at map point (x, y): the latest mud patch covering its track position, else the
/// track's own friction there.
fn surface_friction(track: &Track, mud: &[MudPatch], x: f64, y: f64) -> f64 {
    let s = track.centreline().project([x, y]).s;
    let length = track.centreline().length();
    match mud.iter().rev().find(|m| m.covers(s, length)) {
        Some(m) => m.friction,
        None => track.friction_at(s),
    }
}

impl MudPatch {
    fn covers(&self, s: f64, length: f64) -> bool {
        let (a, b) = (self.from_s.rem_euclid(length), self.to_s.rem_euclid(length));
        if a <= b {
            (a..=b).contains(&s)
        } else {
            s >= a || s <= b
        }
    }
}

impl Simulator {
    /// Builds the world of `track` and places the car at `start` (x, y, yaw) at rest.
    pub fn new(
        track: Arc<Track>,
        params: VehicleParams,
        config: SimConfig,
        start: Pose2,
        seed: u64,
    ) -> Result<Self, SimError> {
        if !(config.physics_hz >= 100.0 && config.physics_hz <= 2000.0) {
            return Err(SimError::Config {
                field: "physics_hz",
                message: format!("must be in 100..2000 Hz, got {}", config.physics_hz),
            });
        }
        if !(1..=64).contains(&config.wheel_substeps) {
            return Err(SimError::Config {
                field: "wheel_substeps",
                message: format!("must be in 1..64, got {}", config.wheel_substeps),
            });
        }
        let dt = 1.0 / config.physics_hz;
        let mut world = TrackWorld::new(&track, dt);
        let ground = track.terrain().height(start.x, start.y);
        let vehicle = Vehicle::spawn(
            &mut world.physics,
            params,
            [start.x, start.y, start.yaw],
            ground,
            config.wheel_substeps,
        );
        // Ray casts find nothing before the broad phase has run once.
        world.physics.detect_collisions(&(), &());
        let imu = ImuModel::new(
            config.imu.clone(),
            ChaCha8Rng::seed_from_u64(derive_seed(seed, "sim.imu")),
        );
        let wheel_rng = ChaCha8Rng::seed_from_u64(derive_seed(seed, "sim.wheels"));
        Ok(Simulator {
            track,
            world,
            vehicle,
            config,
            dt,
            tick: 0,
            imu,
            wheel_rng,
            last_linvel: Vector::ZERO,
            crash: CrashDetector::default(),
            last_control: Control::default(),
            mud: Vec::new(),
        })
    }

    /// The physics step, seconds.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The current simulated time.
    pub fn time(&self) -> SimTime {
        SimTime(self.tick * SimTime::period_of_hz(self.config.physics_hz))
    }

    /// The track.
    pub fn track(&self) -> &Arc<Track> {
        &self.track
    }

    /// The car's parameters.
    pub fn vehicle_params(&self) -> &VehicleParams {
        &self.vehicle.params
    }

    /// Advances one physics step under `control`; returns the crashes that began in it.
    pub fn step(&mut self, control: Control) -> Vec<CrashEvent> {
        self.last_control = control;
        let track = self.track.clone();
        let mud = &self.mud;
        let mu_at = |x: f32, y: f32| surface_friction(&track, mud, x as f64, y as f64) as f32;
        self.vehicle
            .apply_forces(&mut self.world.physics, control, self.dt as f32, mu_at);
        self.world.physics.step();
        self.tick += 1;

        // IMU: specific force from the velocity change (the body is rigid; the sensor sits at
        // the centre of mass), in the body frame.
        let body = &self.world.physics.bodies[self.vehicle.body];
        let v = body.linvel();
        let q = body.position().rotation;
        let accel_world =
            (v - self.last_linvel) / self.dt as f32 - Vector::new(0.0, 0.0, -G as f32);
        self.last_linvel = v;
        let a = q.inverse() * accel_world;
        let w = q.inverse() * body.angvel();
        self.imu.feed(
            [a.x as f64, a.y as f64, a.z as f64],
            [w.x as f64, w.y as f64, w.z as f64],
            self.dt,
        );

        self.detect_crashes()
    }

    fn detect_crashes(&mut self) -> Vec<CrashEvent> {
        let physics = &self.world.physics;
        let barrier_contact = physics
            .contact_pairs_with(self.vehicle.collider)
            .any(|pair| {
                let other = if pair.collider1 == self.vehicle.collider {
                    pair.collider2
                } else {
                    pair.collider1
                };
                pair.has_any_active_contact()
                    && physics
                        .colliders
                        .get(other)
                        .is_some_and(|c| c.user_data == TAG_BARRIER)
            });
        let t = self.true_state();
        let limit = self.track.barrier_distance_at(t.s) + self.track.spec().barrier.thickness + 0.5;
        let inputs = CrashInputs {
            barrier_contact,
            up_z: t.up_z,
            outside_barriers: t.lateral.abs() > limit,
            speed: t.state.speed(),
            driven: self.last_control.throttle.abs() > 0.2,
            time_s: self.time().as_secs_f64(),
        };
        self.crash
            .update(&inputs)
            .into_iter()
            .map(|kind| CrashEvent {
                kind,
                time_s: inputs.time_s,
                s_m: t.s,
                lateral_m: t.lateral,
                x_m: t.state.pose.x,
                y_m: t.state.pose.y,
                speed_mps: t.state.speed(),
            })
            .collect()
    }

    /// The true state now.
    pub fn true_state(&self) -> TrueState {
        let body = &self.world.physics.bodies[self.vehicle.body];
        let pose = body.position();
        let q = pose.rotation;
        let p = pose.translation;
        let fwd = q * Vector::X;
        let up = q * Vector::Z;
        let yaw = (fwd.y as f64).atan2(fwd.x as f64);
        // Velocities in the heading frame (body x projected on the ground), as the stack's
        // planar models use them.
        let v = body.linvel();
        let (sy, cy) = yaw.sin_cos();
        let vx = cy * v.x as f64 + sy * v.y as f64;
        let vy = -sy * v.x as f64 + cy * v.y as f64;
        let left = q * Vector::Y;
        let roll = (-(left.z as f64)).asin();
        let pitch = (-(fwd.z as f64)).asin();
        let w = body.angvel();
        let proj = self.track.centreline().project([p.x as f64, p.y as f64]);
        let r = self.vehicle.params.tire.radius;
        let mut wheel_surface_speed = [0.0; 4];
        let mut wheel_load = [0.0; 4];
        let mut wheel_slip_angle = [0.0; 4];
        for i in 0..WHEELS {
            wheel_slip_angle[i] = self.vehicle.contacts[i].slip_angle as f64;
            wheel_surface_speed[i] = self.vehicle.omega[i] as f64 * r;
            wheel_load[i] = self.vehicle.contacts[i].load as f64;
        }
        let max_steer = self.vehicle.params.steering.max_angle_deg.to_radians();
        TrueState {
            state: VehicleState {
                stamp: self.time(),
                pose: Pose2 {
                    x: p.x as f64,
                    y: p.y as f64,
                    yaw,
                },
                vx,
                vy,
                yaw_rate: w.z as f64,
                roll,
                steering: self.vehicle.steer as f64 / max_steer,
            },
            z: p.z as f64,
            pitch,
            s: proj.s,
            lateral: proj.lateral,
            wheel_surface_speed,
            wheel_load,
            wheel_slip_angle,
            up_z: up.z as f64,
        }
    }

    /// The chassis pose now (centre of mass and orientation), for the camera.
    pub fn chassis_pose(&self) -> crate::camera::ChassisPose {
        let pose = self.world.physics.bodies[self.vehicle.body].position();
        let (p, q) = (pose.translation, pose.rotation);
        crate::camera::ChassisPose {
            position: [p.x as f64, p.y as f64, p.z as f64],
            rotation: [q.w as f64, q.x as f64, q.y as f64, q.z as f64],
        }
    }

    /// An IMU sample now.
    pub fn imu_sample(&mut self) -> ImuSample {
        let stamp = self.time();
        self.imu.sample(stamp)
    }

    /// Wheel-encoder speeds now (omega * r per wheel, with noise).
    pub fn wheel_speeds(&mut self) -> WheelSpeeds {
        let r = self.vehicle.params.tire.radius;
        let mut speeds = [0.0; 4];
        for (i, s) in speeds.iter_mut().enumerate() {
            let n: f64 = StandardNormal.sample(&mut self.wheel_rng);
            *s = self.vehicle.omega[i] as f64 * r + self.config.wheel_speed_noise * n;
        }
        WheelSpeeds {
            stamp: self.time(),
            speeds,
        }
    }

    /// Moves the car to `pose` at rest (used by kidnapping faults and tests).
    pub fn teleport(&mut self, pose: Pose2) {
        let ground = self.track.terrain().height(pose.x, pose.y);
        let z = ground + self.vehicle.params.chassis.cg_height;
        let body = &mut self.world.physics.bodies[self.vehicle.body];
        body.set_position(
            Pose::from_parts(
                Vector::new(pose.x as f32, pose.y as f32, z as f32),
                Rotation::from_rotation_z(pose.yaw as f32),
            ),
            true,
        );
        body.set_linvel(Vector::ZERO, true);
        body.set_angvel(Vector::ZERO, true);
        self.vehicle.omega = [0.0; 4];
        self.last_linvel = Vector::ZERO;
    }

    /// The surface friction under the car's centre of mass now (mud included).
    pub fn friction_under_car(&self) -> f64 {
        let p = self.world.physics.bodies[self.vehicle.body]
            .position()
            .translation;
        surface_friction(&self.track, &self.mud, p.x as f64, p.y as f64)
    }

    /// Replaces the run-time friction patches (mud faults); the latest patch wins where they
    /// overlap, and the track's own patches apply elsewhere.
    pub fn set_mud(&mut self, patches: Vec<MudPatch>) {
        self.mud = patches;
    }

    /// Moves the car to `pose` keeping its forward speed (a kidnapping).
    pub fn relocate(&mut self, pose: Pose2) {
        let speed = self.true_state().state.vx;
        self.teleport(pose);
        self.set_forward_speed(speed.max(0.0));
    }

    /// Sets the car's velocity along its heading (tests start runs already moving).
    pub fn set_forward_speed(&mut self, speed: f64) {
        let body = &mut self.world.physics.bodies[self.vehicle.body];
        let fwd = body.position().rotation * Vector::X;
        let v = fwd * speed as f32;
        body.set_linvel(v, true);
        self.last_linvel = v;
        let r = self.vehicle.params.tire.radius;
        self.vehicle.omega = [(speed / r) as f32; 4];
    }
}
