//! The `faults:` entries of a scenario, as written, and their checks.

use super::timeline::{Fault, FaultAction, Trigger};
use serde::{Deserialize, Serialize};
use sim::camera::CameraFault;

/// What a fault does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// Camera frames black (oracle perception: no map delivered).
    CameraBlackout,
    /// The camera repeats its last frame (oracle perception: repeats its last map).
    CameraFrozen,
    /// Extra sensor noise on the frames, `std` in 8-bit levels.
    CameraNoise,
    /// Exposure multiplied by `gain`.
    CameraExposure,
    /// Glare of `strength` (0 to 1).
    CameraGlare,
    /// A step in the IMU biases: `accel` (m/s^2) and `gyro` (rad/s), body frame.
    ImuBias,
    /// Extra IMU white noise: `accel_std` (m/s^2) and `gyro_std` (rad/s).
    ImuNoise,
    /// No IMU samples.
    ImuDropout,
    /// No wheel-speed samples.
    WheelDropout,
    /// Wheel speeds multiplied by `scale`.
    WheelScale,
    /// Friction `friction` from `from_m` to `to_m` past the start line.
    Mud,
    /// The car (`target: vehicle`) or the estimate (`target: estimate`) jumps by `offset`
    /// [forward m, left m, yaw deg] in the car's frame.
    Kidnap,
    /// `latency_ms` more on a `stage` (`perception`, `estimation` or `controller`).
    Latency,
    /// The perception output corrupted: `mode` `noise` (add `amount` of noise), `zero`, `invert`
    /// or `shift` (by `amount` pixels sideways).
    CorruptMap,
}

/// What a kidnapping moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KidnapTarget {
    /// The car itself.
    Vehicle,
    /// The estimator's belief (the particles).
    Estimate,
}

/// A stage of the loop that can be slowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LatencyStage {
    /// Camera to cost map.
    Perception,
    /// The estimate handed to the controller.
    Estimation,
    /// The controller's command.
    Controller,
}

/// How a corrupted network output is corrupted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CorruptMode {
    /// White noise of `amount`, clipped to 0..1.
    Noise,
    /// All zeros (everything looks like the centreline).
    Zero,
    /// 1 - value.
    Invert,
    /// Shifted sideways by `amount` pixels.
    Shift,
}

/// When a fault starts: every condition given must hold.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TriggerFile {
    /// At or after this simulated time, s.
    pub time_s: Option<f64>,
    /// When the car is this far past the start line in the lap, m.
    pub s_m: Option<f64>,
    /// In this lap (1 is the first) or later.
    pub lap: Option<u32>,
}

/// One entry of `faults:`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultFile {
    /// What it does.
    pub kind: FaultKind,
    /// A name for reports (defaults to the kind and its index).
    #[serde(default)]
    pub name: Option<String>,
    /// When it starts (default: at once).
    #[serde(default)]
    pub at: TriggerFile,
    /// How long it lasts, s (default: to the end of the run; kidnaps are instantaneous).
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// camera_noise: noise, 8-bit levels.
    #[serde(default)]
    pub std: Option<f64>,
    /// camera_exposure: gain.
    #[serde(default)]
    pub gain: Option<f64>,
    /// camera_glare: strength 0..1.
    #[serde(default)]
    pub strength: Option<f64>,
    /// imu_bias: accelerometer step, m/s^2.
    #[serde(default)]
    pub accel: Option<[f64; 3]>,
    /// imu_bias: gyro step, rad/s.
    #[serde(default)]
    pub gyro: Option<[f64; 3]>,
    /// imu_noise: extra accelerometer noise, m/s^2.
    #[serde(default)]
    pub accel_std: Option<f64>,
    /// imu_noise: extra gyro noise, rad/s.
    #[serde(default)]
    pub gyro_std: Option<f64>,
    /// wheel_scale: factor.
    #[serde(default)]
    pub scale: Option<f64>,
    /// mud: friction.
    #[serde(default)]
    pub friction: Option<f64>,
    /// mud: start of the stretch, m past the start line.
    #[serde(default)]
    pub from_m: Option<f64>,
    /// mud: end of the stretch, m past the start line.
    #[serde(default)]
    pub to_m: Option<f64>,
    /// kidnap: what jumps.
    #[serde(default)]
    pub target: Option<KidnapTarget>,
    /// kidnap: [forward m, left m, yaw deg] in the car's frame.
    #[serde(default)]
    pub offset: Option<[f64; 3]>,
    /// latency: the stage.
    #[serde(default)]
    pub stage: Option<LatencyStage>,
    /// latency: added milliseconds.
    #[serde(default)]
    pub latency_ms: Option<f64>,
    /// corrupt_map: how.
    #[serde(default)]
    pub mode: Option<CorruptMode>,
    /// corrupt_map: noise level or shift in pixels.
    #[serde(default)]
    pub amount: Option<f64>,
}

/// What the run has, for checking faults against it.
#[derive(Debug, Clone, Copy)]
pub struct RunStages {
    /// The run has a perception stage (a particle filter fed by perception).
    pub perception: bool,
    /// The estimator is a particle filter.
    pub particle_filter: bool,
}

impl FaultFile {
    /// Checks the entry and resolves it; `Err((field, message))` names the offending field
    /// relative to the entry.
    pub fn resolve(&self, index: usize, stages: RunStages) -> Result<Fault, (String, String)> {
        let need = |v: Option<f64>, field: &str| {
            v.ok_or_else(|| {
                (
                    field.to_owned(),
                    format!("a {:?} fault needs `{field}`", self.kind),
                )
            })
        };
        let positive = |v: f64, field: &str| {
            if v > 0.0 && v.is_finite() {
                Ok(v)
            } else {
                Err((field.to_owned(), format!("must be positive, got {v}")))
            }
        };
        let action = match self.kind {
            FaultKind::CameraBlackout => FaultAction::Camera(CameraFault::Blackout),
            FaultKind::CameraFrozen => FaultAction::Camera(CameraFault::Frozen),
            FaultKind::CameraNoise => {
                FaultAction::Camera(CameraFault::Noise(positive(need(self.std, "std")?, "std")?))
            }
            FaultKind::CameraExposure => FaultAction::Camera(CameraFault::Exposure(positive(
                need(self.gain, "gain")?,
                "gain",
            )?)),
            FaultKind::CameraGlare => {
                let s = need(self.strength, "strength")?;
                if !(0.0..=1.0).contains(&s) {
                    return Err(("strength".into(), format!("must be in 0..1, got {s}")));
                }
                FaultAction::Camera(CameraFault::Glare(s))
            }
            FaultKind::ImuBias => {
                if self.accel.is_none() && self.gyro.is_none() {
                    return Err((
                        "accel".into(),
                        "an imu_bias fault needs `accel`, `gyro` or both".into(),
                    ));
                }
                FaultAction::ImuBias {
                    accel: self.accel.unwrap_or_default(),
                    gyro: self.gyro.unwrap_or_default(),
                }
            }
            FaultKind::ImuNoise => {
                if self.accel_std.is_none() && self.gyro_std.is_none() {
                    return Err((
                        "accel_std".into(),
                        "an imu_noise fault needs `accel_std`, `gyro_std` or both".into(),
                    ));
                }
                FaultAction::ImuNoise {
                    accel_std: self.accel_std.unwrap_or(0.0),
                    gyro_std: self.gyro_std.unwrap_or(0.0),
                }
            }
            FaultKind::ImuDropout => FaultAction::ImuDropout,
            FaultKind::WheelDropout => FaultAction::WheelDropout,
            FaultKind::WheelScale => {
                FaultAction::WheelScale(positive(need(self.scale, "scale")?, "scale")?)
            }
            FaultKind::Mud => FaultAction::Mud {
                friction: positive(need(self.friction, "friction")?, "friction")?,
                from_m: need(self.from_m, "from_m")?,
                to_m: need(self.to_m, "to_m")?,
            },
            FaultKind::Kidnap => {
                let target = self.target.ok_or_else(|| {
                    (
                        "target".to_string(),
                        "a kidnap needs `target: vehicle` or `target: estimate`".to_string(),
                    )
                })?;
                if target == KidnapTarget::Estimate && !stages.particle_filter {
                    return Err(("target".into(), "kidnapping the estimate needs the particle filter (estimation.mode: particle_filter)".into()));
                }
                let offset = self.offset.ok_or_else(|| {
                    (
                        "offset".to_string(),
                        "a kidnap needs `offset: [forward, left, yaw_deg]`".to_string(),
                    )
                })?;
                FaultAction::Kidnap { target, offset }
            }
            FaultKind::Latency => {
                let stage = self.stage.ok_or_else(|| {
                    (
                        "stage".to_string(),
                        "a latency fault needs `stage`".to_string(),
                    )
                })?;
                if stage == LatencyStage::Perception && !stages.perception {
                    return Err((
                        "stage".into(),
                        "this run has no perception stage (estimation.mode is ground_truth)".into(),
                    ));
                }
                FaultAction::Latency {
                    stage,
                    ms: positive(need(self.latency_ms, "latency_ms")?, "latency_ms")?,
                }
            }
            FaultKind::CorruptMap => {
                if !stages.perception {
                    return Err(("kind".into(), "this run has no perception stage to corrupt (estimation.mode is ground_truth)".into()));
                }
                let mode = self.mode.ok_or_else(|| {
                    (
                        "mode".to_string(),
                        "a corrupt_map fault needs `mode`".to_string(),
                    )
                })?;
                let amount = match mode {
                    CorruptMode::Noise | CorruptMode::Shift => {
                        positive(need(self.amount, "amount")?, "amount")?
                    }
                    _ => self.amount.unwrap_or(0.0),
                };
                FaultAction::CorruptMap { mode, amount }
            }
        };
        if let Some(d) = self.duration_s {
            positive(d, "duration_s")?;
        }
        let t = &self.at;
        if let Some(v) = t.time_s {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(("at.time_s".into(), format!("must not be negative, got {v}")));
            }
        }
        if t.lap == Some(0) {
            return Err(("at.lap".into(), "laps count from 1".into()));
        }
        Ok(Fault {
            name: self.name.clone().unwrap_or_else(|| {
                format!(
                    "{}#{index}",
                    serde_yaml::to_string(&self.kind).unwrap_or_default().trim()
                )
            }),
            action,
            trigger: Trigger {
                time_s: t.time_s,
                s_m: t.s_m,
                lap: t.lap.map(|l| l as usize),
            },
            duration_s: if matches!(self.kind, FaultKind::Kidnap) {
                None
            } else {
                self.duration_s
            },
        })
    }
}
