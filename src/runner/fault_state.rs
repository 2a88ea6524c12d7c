//! The faults of a run applied to the loop's parts: what is broken now.

use crate::faults::{CorruptMode, Fault, FaultAction, FaultTimeline, KidnapTarget, LatencyStage};
use msgs::Pose2;
use sim::camera::CameraFault;
use sim::{MudPatch, SensorFaultInjector, SensorFaults};
use tracks::Track;

/// The faults active now, as the loop's parts need them.
pub struct FaultState {
    /// The timeline.
    pub timeline: FaultTimeline,
    /// IMU and wheel-encoder faults.
    pub sensors: SensorFaultInjector,
    /// Camera faults (also read by oracle perception: blackout and frozen).
    pub camera: Vec<CameraFault>,
    /// Added latency per stage, ms: perception, estimation, controller.
    pub latency_ms: [f64; 3],
    /// Corruptions of the perception output.
    pub corrupt: Vec<(CorruptMode, f64)>,
    /// Friction patches.
    pub mud: Vec<MudPatch>,
}

/// What a fault that just started asks of the loop at once.
pub enum Instant {
    /// Move the car to this pose (keeping its speed).
    MoveVehicle(Pose2),
    /// Shift the estimate by (dx, dy, dyaw) in the map frame.
    ShiftEstimate([f64; 3]),
}

impl FaultState {
    /// The faults of a run with `seed`.
    pub fn new(faults: Vec<Fault>, seed: u64) -> Self {
        FaultState {
            timeline: FaultTimeline::new(faults),
            sensors: SensorFaultInjector::new(seed),
            camera: Vec::new(),
            latency_ms: [0.0; 3],
            corrupt: Vec::new(),
            mud: Vec::new(),
        }
    }

    /// Advances the timeline; returns the instantaneous actions of faults that started now and
    /// whether the active set changed. `pose` is the car's true pose (kidnap offsets are in its
    /// frame).
    pub fn update(
        &mut self,
        t: f64,
        lap: usize,
        in_lap_m: f64,
        pose: Pose2,
        track: &Track,
        sign: f64,
    ) -> (Vec<Instant>, bool) {
        if self.timeline.is_empty() {
            return (Vec::new(), false);
        }
        let (started, changed) = self.timeline.update(t, lap, in_lap_m);
        let mut instants = Vec::new();
        for i in started {
            if let FaultAction::Kidnap { target, offset } = self.timeline.fault(i).action {
                let (s, c) = pose.yaw.sin_cos();
                let d = [
                    c * offset[0] - s * offset[1],
                    s * offset[0] + c * offset[1],
                    offset[2].to_radians(),
                ];
                instants.push(match target {
                    KidnapTarget::Vehicle => Instant::MoveVehicle(Pose2 {
                        x: pose.x + d[0],
                        y: pose.y + d[1],
                        yaw: pose.yaw + d[2],
                    }),
                    KidnapTarget::Estimate => Instant::ShiftEstimate(d),
                });
            }
        }
        if changed {
            self.recompute(track, sign);
        }
        (instants, changed)
    }

    fn recompute(&mut self, track: &Track, sign: f64) {
        let mut sensors = SensorFaults::default();
        self.camera.clear();
        self.latency_ms = [0.0; 3];
        self.corrupt.clear();
        self.mud.clear();
        for a in self.timeline.active() {
            match *a {
                FaultAction::Camera(c) => self.camera.push(c),
                FaultAction::ImuBias { accel, gyro } => {
                    for k in 0..3 {
                        sensors.accel_bias_step[k] += accel[k];
                        sensors.gyro_bias_step[k] += gyro[k];
                    }
                }
                FaultAction::ImuNoise {
                    accel_std,
                    gyro_std,
                } => {
                    sensors.accel_extra_noise = sensors.accel_extra_noise.hypot(accel_std);
                    sensors.gyro_extra_noise = sensors.gyro_extra_noise.hypot(gyro_std);
                }
                FaultAction::ImuDropout => sensors.imu_dropout = true,
                FaultAction::WheelDropout => sensors.wheel_dropout = true,
                FaultAction::WheelScale(k) => {
                    sensors.wheel_scale = Some(sensors.wheel_scale.unwrap_or(1.0) * k)
                }
                FaultAction::Mud {
                    friction,
                    from_m,
                    to_m,
                } => {
                    // Distances past the start line along the driving direction, to track s.
                    let a = track.start_s() + sign * from_m;
                    let b = track.start_s() + sign * to_m;
                    let (from_s, to_s) = if sign > 0.0 { (a, b) } else { (b, a) };
                    self.mud.push(MudPatch {
                        from_s,
                        to_s,
                        friction,
                    });
                }
                FaultAction::Latency { stage, ms } => {
                    let k = match stage {
                        LatencyStage::Perception => 0,
                        LatencyStage::Estimation => 1,
                        LatencyStage::Controller => 2,
                    };
                    self.latency_ms[k] += ms;
                }
                FaultAction::CorruptMap { mode, amount } => self.corrupt.push((mode, amount)),
                FaultAction::Kidnap { .. } => {}
            }
        }
        self.sensors.faults = sensors;
    }

    /// Whether the camera is blacked out.
    pub fn blackout(&self) -> bool {
        self.camera.contains(&CameraFault::Blackout)
    }

    /// Whether the camera is frozen.
    pub fn frozen(&self) -> bool {
        self.camera.contains(&CameraFault::Frozen)
    }

    /// What the camera faults active now do to a map perception hands over.
    pub fn map_faults(&self) -> super::vision_task::MapFaults {
        super::vision_task::MapFaults {
            blackout: self.blackout(),
            frozen: self.frozen(),
            corrupt: self.corrupt.clone(),
        }
    }
}
