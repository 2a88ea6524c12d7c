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

impl FaultKind {
    /// The kind as fault files write it (`camera_blackout`).
    pub fn name(self) -> String {
        serde_yaml::to_string(&self)
            .map(|t| t.trim().to_owned())
            .unwrap_or_default()
    }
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

/// The fields every fault entry has, whatever its kind.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultCommon {
    /// A name for reports (defaults to the kind and its index).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// When it starts (default: at once).
    #[serde(default)]
    pub at: TriggerFile,
    /// How long it lasts, s (default: to the end of the run; kidnaps are instantaneous).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
}

/// The keys of [`FaultCommon`], accepted in an entry of any kind.
const COMMON_FIELDS: [&str; 3] = ["name", "at", "duration_s"];

/// A fault kind without parameters of its own.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoParams {}

/// `camera_noise`: extra sensor noise on the frames.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraNoiseParams {
    /// Noise, 8-bit levels.
    pub std: f64,
}

/// `camera_exposure`: the exposure multiplied.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraExposureParams {
    /// Gain.
    pub gain: f64,
}

/// `camera_glare`: glare over the frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraGlareParams {
    /// Strength, 0 to 1.
    pub strength: f64,
}

/// `imu_bias`: a step in the IMU biases (at least one of the two).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImuBiasParams {
    /// Accelerometer step, m/s^2, body frame.
    #[serde(default)]
    pub accel: Option<[f64; 3]>,
    /// Gyro step, rad/s, body frame.
    #[serde(default)]
    pub gyro: Option<[f64; 3]>,
}

/// `imu_noise`: extra IMU white noise (at least one of the two).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImuNoiseParams {
    /// Extra accelerometer noise, m/s^2.
    #[serde(default)]
    pub accel_std: Option<f64>,
    /// Extra gyro noise, rad/s.
    #[serde(default)]
    pub gyro_std: Option<f64>,
}

/// `wheel_scale`: wheel speeds multiplied.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelScaleParams {
    /// Factor.
    pub scale: f64,
}

/// `mud`: a stretch of low friction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MudParams {
    /// Friction coefficient.
    pub friction: f64,
    /// Start of the stretch, m past the start line.
    pub from_m: f64,
    /// End of the stretch, m past the start line.
    pub to_m: f64,
}

/// `kidnap`: the car or the estimate jumps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KidnapParams {
    /// What jumps.
    pub target: KidnapTarget,
    /// [forward m, left m, yaw deg] in the car's frame.
    pub offset: [f64; 3],
}

/// `latency`: a stage slowed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatencyParams {
    /// The stage.
    pub stage: LatencyStage,
    /// Added milliseconds.
    pub latency_ms: f64,
}

/// `corrupt_map`: the perception output corrupted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorruptMapParams {
    /// How.
    pub mode: CorruptMode,
    /// Noise level, or the shift in pixels (needed by `noise` and `shift`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amount: Option<f64>,
}

/// A fault's kind with that kind's own fields, tagged by `kind` in the file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FaultSpec {
    /// Camera frames black (oracle perception: no map delivered).
    CameraBlackout(NoParams),
    /// The camera repeats its last frame (oracle perception: repeats its last map).
    CameraFrozen(NoParams),
    /// Extra sensor noise on the frames.
    CameraNoise(CameraNoiseParams),
    /// Exposure multiplied.
    CameraExposure(CameraExposureParams),
    /// Glare.
    CameraGlare(CameraGlareParams),
    /// A step in the IMU biases.
    ImuBias(ImuBiasParams),
    /// Extra IMU white noise.
    ImuNoise(ImuNoiseParams),
    /// No IMU samples.
    ImuDropout(NoParams),
    /// No wheel-speed samples.
    WheelDropout(NoParams),
    /// Wheel speeds scaled.
    WheelScale(WheelScaleParams),
    /// A stretch of low friction.
    Mud(MudParams),
    /// The car or the estimate jumps.
    Kidnap(KidnapParams),
    /// A stage slowed.
    Latency(LatencyParams),
    /// The perception output corrupted.
    CorruptMap(CorruptMapParams),
}

impl FaultSpec {
    /// The kind.
    pub fn kind(&self) -> FaultKind {
        match self {
            FaultSpec::CameraBlackout(_) => FaultKind::CameraBlackout,
            FaultSpec::CameraFrozen(_) => FaultKind::CameraFrozen,
            FaultSpec::CameraNoise(_) => FaultKind::CameraNoise,
            FaultSpec::CameraExposure(_) => FaultKind::CameraExposure,
            FaultSpec::CameraGlare(_) => FaultKind::CameraGlare,
            FaultSpec::ImuBias(_) => FaultKind::ImuBias,
            FaultSpec::ImuNoise(_) => FaultKind::ImuNoise,
            FaultSpec::ImuDropout(_) => FaultKind::ImuDropout,
            FaultSpec::WheelDropout(_) => FaultKind::WheelDropout,
            FaultSpec::WheelScale(_) => FaultKind::WheelScale,
            FaultSpec::Mud(_) => FaultKind::Mud,
            FaultSpec::Kidnap(_) => FaultKind::Kidnap,
            FaultSpec::Latency(_) => FaultKind::Latency,
            FaultSpec::CorruptMap(_) => FaultKind::CorruptMap,
        }
    }

    /// Reads a kind's own fields (the entry without `kind` and the common fields).
    fn from_params(kind: FaultKind, params: serde_yaml::Value) -> Result<Self, String> {
        use crate::scenario::located::from_value as de;
        Ok(match kind {
            FaultKind::CameraBlackout => FaultSpec::CameraBlackout(de(params)?),
            FaultKind::CameraFrozen => FaultSpec::CameraFrozen(de(params)?),
            FaultKind::CameraNoise => FaultSpec::CameraNoise(de(params)?),
            FaultKind::CameraExposure => FaultSpec::CameraExposure(de(params)?),
            FaultKind::CameraGlare => FaultSpec::CameraGlare(de(params)?),
            FaultKind::ImuBias => FaultSpec::ImuBias(de(params)?),
            FaultKind::ImuNoise => FaultSpec::ImuNoise(de(params)?),
            FaultKind::ImuDropout => FaultSpec::ImuDropout(de(params)?),
            FaultKind::WheelDropout => FaultSpec::WheelDropout(de(params)?),
            FaultKind::WheelScale => FaultSpec::WheelScale(de(params)?),
            FaultKind::Mud => FaultSpec::Mud(de(params)?),
            FaultKind::Kidnap => FaultSpec::Kidnap(de(params)?),
            FaultKind::Latency => FaultSpec::Latency(de(params)?),
            FaultKind::CorruptMap => FaultSpec::CorruptMap(de(params)?),
        })
    }
}

/// One entry of `faults:`: `kind`, the fields every fault has, and that kind's own fields. A
/// field of another kind, or a required field left out, is an error that names the field.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultFile {
    /// Name, trigger and duration.
    #[serde(flatten)]
    pub common: FaultCommon,
    /// The kind and its parameters.
    #[serde(flatten)]
    pub spec: FaultSpec,
}

impl FaultFile {
    /// What it does.
    pub fn kind(&self) -> FaultKind {
        self.spec.kind()
    }

    /// Reads an entry from its YAML value; errors name the field as a located message (see
    /// [`crate::scenario::located`]).
    fn from_value(value: serde_yaml::Value) -> Result<Self, String> {
        use crate::scenario::located;
        let serde_yaml::Value::Mapping(mut entry) = value else {
            return Err("a fault entry must be a mapping with `kind` and its fields".into());
        };
        let Some(kind) = entry.remove("kind") else {
            return Err(
                "missing field `kind` (the fault's kind, for example `camera_blackout`)".into(),
            );
        };
        let kind: FaultKind = located::from_value(kind).map_err(|m| located::nested("kind", &m))?;
        let mut common = serde_yaml::Mapping::new();
        for key in COMMON_FIELDS {
            if let Some(v) = entry.remove(key) {
                common.insert(key.into(), v);
            }
        }
        let common: FaultCommon = located::from_value(serde_yaml::Value::Mapping(common))?;
        let spec = FaultSpec::from_params(kind, serde_yaml::Value::Mapping(entry))
            .map_err(|m| format!("{m} (in a `{}` fault)", kind.name()))?;
        Ok(FaultFile { common, spec })
    }
}

impl<'de> Deserialize<'de> for FaultFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let value = serde_yaml::Value::deserialize(d)?;
        FaultFile::from_value(value).map_err(serde::de::Error::custom)
    }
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
    /// Checks the entry's values and resolves it; `Err((field, message))` names the offending
    /// field relative to the entry.
    pub fn resolve(&self, index: usize, stages: RunStages) -> Result<Fault, (String, String)> {
        let positive = |v: f64, field: &str| {
            if v > 0.0 && v.is_finite() {
                Ok(v)
            } else {
                Err((field.to_owned(), format!("must be positive, got {v}")))
            }
        };
        let finite = |v: f64, field: &str| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err((field.to_owned(), format!("must be finite, got {v}")))
            }
        };
        let finite3 = |v: &[f64; 3], field: &str| {
            for (k, x) in v.iter().enumerate() {
                finite(*x, &format!("{field}[{k}]"))?;
            }
            Ok::<(), (String, String)>(())
        };
        let action = match self.spec {
            FaultSpec::CameraBlackout(_) => FaultAction::Camera(CameraFault::Blackout),
            FaultSpec::CameraFrozen(_) => FaultAction::Camera(CameraFault::Frozen),
            FaultSpec::CameraNoise(p) => {
                FaultAction::Camera(CameraFault::Noise(positive(p.std, "std")?))
            }
            FaultSpec::CameraExposure(p) => {
                FaultAction::Camera(CameraFault::Exposure(positive(p.gain, "gain")?))
            }
            FaultSpec::CameraGlare(p) => {
                if !(0.0..=1.0).contains(&p.strength) {
                    return Err((
                        "strength".into(),
                        format!("must be in 0..1, got {}", p.strength),
                    ));
                }
                FaultAction::Camera(CameraFault::Glare(p.strength))
            }
            FaultSpec::ImuBias(p) => {
                if p.accel.is_none() && p.gyro.is_none() {
                    return Err((
                        "kind".into(),
                        "an imu_bias fault needs `accel`, `gyro` or both".into(),
                    ));
                }
                let accel = p.accel.unwrap_or_default();
                let gyro = p.gyro.unwrap_or_default();
                finite3(&accel, "accel")?;
                finite3(&gyro, "gyro")?;
                FaultAction::ImuBias { accel, gyro }
            }
            FaultSpec::ImuNoise(p) => {
                if p.accel_std.is_none() && p.gyro_std.is_none() {
                    return Err((
                        "kind".into(),
                        "an imu_noise fault needs `accel_std`, `gyro_std` or both".into(),
                    ));
                }
                FaultAction::ImuNoise {
                    accel_std: p
                        .accel_std
                        .map(|v| positive(v, "accel_std"))
                        .transpose()?
                        .unwrap_or(0.0),
                    gyro_std: p
                        .gyro_std
                        .map(|v| positive(v, "gyro_std"))
                        .transpose()?
                        .unwrap_or(0.0),
                }
            }
            FaultSpec::ImuDropout(_) => FaultAction::ImuDropout,
            FaultSpec::WheelDropout(_) => FaultAction::WheelDropout,
            FaultSpec::WheelScale(p) => FaultAction::WheelScale(positive(p.scale, "scale")?),
            FaultSpec::Mud(p) => FaultAction::Mud {
                friction: positive(p.friction, "friction")?,
                from_m: finite(p.from_m, "from_m")?,
                to_m: finite(p.to_m, "to_m")?,
            },
            FaultSpec::Kidnap(p) => {
                if p.target == KidnapTarget::Estimate && !stages.particle_filter {
                    return Err(("target".into(), "kidnapping the estimate needs the particle filter (estimation.mode: particle_filter)".into()));
                }
                finite3(&p.offset, "offset")?;
                FaultAction::Kidnap {
                    target: p.target,
                    offset: p.offset,
                }
            }
            FaultSpec::Latency(p) => {
                if p.stage == LatencyStage::Perception && !stages.perception {
                    return Err((
                        "stage".into(),
                        "this run has no perception stage (estimation.mode is ground_truth)".into(),
                    ));
                }
                FaultAction::Latency {
                    stage: p.stage,
                    ms: positive(p.latency_ms, "latency_ms")?,
                }
            }
            FaultSpec::CorruptMap(p) => {
                if !stages.perception {
                    return Err(("kind".into(), "this run has no perception stage to corrupt (estimation.mode is ground_truth)".into()));
                }
                let amount = match (p.mode, p.amount) {
                    (CorruptMode::Noise | CorruptMode::Shift, Some(a)) => positive(a, "amount")?,
                    (CorruptMode::Noise | CorruptMode::Shift, None) => {
                        return Err(("mode".into(), "`noise` and `shift` need `amount`".into()))
                    }
                    (_, Some(_)) => {
                        return Err((
                            "amount".into(),
                            "only `noise` and `shift` take an `amount`".into(),
                        ))
                    }
                    (_, None) => 0.0,
                };
                FaultAction::CorruptMap {
                    mode: p.mode,
                    amount,
                }
            }
        };
        let c = &self.common;
        if let Some(d) = c.duration_s {
            if matches!(self.spec, FaultSpec::Kidnap(_)) {
                return Err((
                    "duration_s".into(),
                    "a kidnap is instantaneous: it takes no `duration_s`".into(),
                ));
            }
            positive(d, "duration_s")?;
        }
        let t = &c.at;
        if let Some(v) = t.time_s {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(("at.time_s".into(), format!("must not be negative, got {v}")));
            }
        }
        if let Some(v) = t.s_m {
            finite(v, "at.s_m")?;
        }
        if t.lap == Some(0) {
            return Err(("at.lap".into(), "laps count from 1".into()));
        }
        Ok(Fault {
            name: c
                .name
                .clone()
                .unwrap_or_else(|| format!("{}#{index}", self.kind().name())),
            action,
            trigger: Trigger {
                time_s: t.time_s,
                s_m: t.s_m,
                lap: t.lap.map(|l| l as usize),
            },
            duration_s: c.duration_s,
        })
    }
}

#[cfg(test)]
mod common_fields_tests {
    use super::*;

    #[test]
    fn common_fields_are_the_keys_of_fault_common() {
        // A field added to FaultCommon but not to COMMON_FIELDS would be refused as a field of
        // the kind.
        let every = FaultCommon {
            name: Some("n".into()),
            at: TriggerFile::default(),
            duration_s: Some(1.0),
        };
        let serde_yaml::Value::Mapping(m) = serde_yaml::to_value(&every).unwrap() else {
            panic!("FaultCommon serialises to a mapping");
        };
        let keys: Vec<&str> = m.keys().filter_map(|k| k.as_str()).collect();
        assert_eq!(keys, COMMON_FIELDS);
    }
}
