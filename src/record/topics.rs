//! The topics of a recording, their schemas and the metadata record's name: one list that the
//! recorder, replay and the documentation share.

/// Camera frames (`foxglove.CompressedImage`, PNG).
pub const IMAGE: &str = "/camera/image";
/// The camera's intrinsics (`foxglove.CameraCalibration`).
pub const CALIBRATION: &str = "/camera/calibration";
/// The frame tree world -> base_link -> camera (`foxglove.FrameTransforms`).
pub const TF: &str = "/tf";
/// The true pose (`foxglove.PoseInFrame`).
pub const POSE_TRUE: &str = "/pose/true";
/// The estimate the controller used (`foxglove.PoseInFrame`).
pub const POSE_ESTIMATE: &str = "/pose/estimate";
/// A subsample of the particles with their weights (`foxglove.PointCloud`).
pub const PARTICLES: &str = "/filter/particles";
/// The local cost map delivered to the filter (`foxglove.Grid`).
pub const MAP_PERCEIVED: &str = "/costmap/perceived";
/// The true local cost map at the same pose (`foxglove.Grid`).
pub const MAP_TRUE: &str = "/costmap/true";
/// The track's barriers, edges and centreline (`foxglove.SceneUpdate`).
pub const TRACK: &str = "/track";
/// MPPI's plan and some of its rollouts (`foxglove.SceneUpdate`).
pub const MPPI: &str = "/mppi/paths";
/// Faults, crashes and laps (`foxglove.Log`).
pub const EVENTS: &str = "/events";
/// The IMU samples the stack received (JSON, `rally.ImuSample`).
pub const IMU: &str = "/sensors/imu";
/// The wheel speeds the stack received (JSON, `rally.WheelSpeeds`).
pub const WHEELS: &str = "/sensors/wheels";
/// Every trace column (JSON, `rally.TraceRow`).
pub const TRACE: &str = "/trace";
/// The estimator's inputs tick by tick (JSON, `rally.EstimatorTick`): what replay feeds the
/// filter again.
pub const ESTIMATOR: &str = "/rally/estimator";
/// The metadata record: name, scenario (as written and resolved), seed, track, version.
pub const METADATA: &str = "rally";
/// The metadata record written at the end: outcome and simulated time.
pub const RUN_METADATA: &str = "rally.run";

/// JSON schema of `rally.ImuSample`.
pub const IMU_SCHEMA: &str = r#"{"type":"object","title":"rally.ImuSample","properties":{"stamp":{"type":"integer","description":"simulated time, ns"},"accel":{"type":"array","items":{"type":"number"},"description":"body-frame specific force, m/s^2"},"gyro":{"type":"array","items":{"type":"number"},"description":"body-frame angular rate, rad/s"}}}"#;
/// JSON schema of `rally.WheelSpeeds`.
pub const WHEELS_SCHEMA: &str = r#"{"type":"object","title":"rally.WheelSpeeds","properties":{"stamp":{"type":"integer","description":"simulated time, ns"},"speeds":{"type":"array","items":{"type":"number"},"description":"wheel surface speeds FL, FR, RL, RR, m/s"}}}"#;
/// JSON schema of the project's other JSON messages (objects; fields as documented).
pub const OBJECT_SCHEMA: &str = r#"{"type":"object"}"#;
