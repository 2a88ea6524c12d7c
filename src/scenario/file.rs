use serde::{Deserialize, Serialize};
use sim::camera::{
    CameraEffects, CameraMount, CameraParams, GraphicsBackend, Lighting, SceneParams,
};
use sim::{SimConfig, VehicleParams};
use stack::{CostWeights, MppiConfig};
use std::path::PathBuf;
use tracks::Direction;

/// A scenario file exactly as written (the "low" form).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name of the run; results go to `<output.dir>/<name>/`. Defaults to the file's stem.
    #[serde(default)]
    pub name: Option<String>,
    /// Free text: what the scenario shows.
    #[serde(default)]
    pub description: String,
    /// The track: a file relative to the scenario file, or `generate: { seed, ... }`.
    pub track: TrackSource,
    /// Driving direction; defaults to the track's nominal direction.
    #[serde(default)]
    pub direction: Option<Direction>,
    /// Seed of every random stream of the run.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Laps to drive; the run ends when they are done.
    #[serde(default)]
    pub laps: Option<u32>,
    /// Time limit of the run in simulated seconds (defaults to 60 s per lap, at least 30 s).
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Where the car starts.
    #[serde(default)]
    pub start: StartFile,
    /// Overrides of the car's physical parameters.
    #[serde(default)]
    pub vehicle: VehicleParams,
    /// Overrides of the simulator's settings (rates, sensor noise).
    #[serde(default)]
    pub sim: SimConfig,
    /// The controller.
    #[serde(default)]
    pub controller: ControllerFile,
    /// What the controller drives for.
    pub objective: ObjectiveFile,
    /// Where the controller's state comes from.
    #[serde(default)]
    pub estimation: EstimationFile,
    /// What a crash does to the run.
    #[serde(default)]
    pub crash_policy: CrashPolicy,
    /// When the car at a standstill with laps to drive has stalled (a stall ends the run as
    /// a crash does under `crash_policy: end`).
    #[serde(default)]
    pub stall: crate::scoring_stall::StallFile,
    /// Runs of the scenario: seeds `seed` to `seed + seeds - 1` (default 1).
    #[serde(default)]
    pub seeds: Option<u32>,
    /// Faults on a timeline.
    #[serde(default)]
    pub faults: Vec<crate::faults::FaultFile>,
    /// What must hold (default: the laps asked for, no crash, the estimator tracked).
    #[serde(default)]
    pub assert: Option<crate::assertions::AssertFile>,
    /// The camera: resolution, mount, lighting, effects and scene (used when frames are saved
    /// or a perception network needs them).
    #[serde(default)]
    pub camera: CameraFile,
    /// What the run writes.
    #[serde(default)]
    pub output: OutputFile,
    /// Each stage's latency in simulated time.
    #[serde(default)]
    pub latency: LatencyFile,
    /// How the loop runs its stages (never what it computes).
    #[serde(default)]
    pub execution: ExecutionFile,
}

/// Each stage's latency, in simulated milliseconds: the time from the instant a stage's input
/// is valid to the instant its output is used. The defaults are what the paper's car had, or one
/// period of the stage where the paper gives only its rate.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LatencyFile {
    /// Camera exposure, readout and transfer: a frame reaches the computer this long after the
    /// instant it shows. Default 17 ms: one frame period of the paper's Flea3 at its 60 Hz.
    pub camera_ms: f64,
    /// The network's inference on a frame. Default 17 ms: the paper ran its networks at the
    /// camera's full 60 Hz, so inference took at most one 60 Hz period.
    pub perception_ms: f64,
    /// The filter's update and estimate: an estimate of time t reaches the controller at
    /// t + this. Default 5 ms: one period of the filter's 200 Hz propagation.
    pub estimation_ms: f64,
    /// MPPI's optimisation: a command computed from the state at t takes effect at t + this.
    /// Default 20 ms: one period of the 50 Hz controller (the command of one control step is
    /// applied at the next).
    pub controller_ms: f64,
}

impl Default for LatencyFile {
    fn default() -> Self {
        LatencyFile {
            camera_ms: 17.0,
            perception_ms: 17.0,
            estimation_ms: 5.0,
            controller_ms: 20.0,
        }
    }
}

impl LatencyFile {
    /// No latency anywhere: every stage's output is used in the tick its input was valid.
    pub fn zero() -> Self {
        LatencyFile {
            camera_ms: 0.0,
            perception_ms: 0.0,
            estimation_ms: 0.0,
            controller_ms: 0.0,
        }
    }
}

/// How the loop runs its stages. Results never depend on it: same bytes either way.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExecutionFile {
    /// Run MPPI and the camera and perception on their own threads while the simulation
    /// advances to the time their output is due (`false`: every stage in turn on one thread).
    pub pipelined: bool,
}

impl Default for ExecutionFile {
    fn default() -> Self {
        ExecutionFile { pipelined: true }
    }
}

/// The camera section of a scenario.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraFile {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Horizontal field of view, degrees.
    pub fov_deg: f64,
    /// Frame rate, Hz.
    pub rate_hz: f64,
    /// Mounting on the chassis.
    pub mount: CameraMount,
    /// Graphics API (`auto`, `vulkan`, `gl`, `metal`, `dx12`).
    pub backend: GraphicsBackend,
    /// Sun, sky light, exposure and white balance.
    pub lighting: Lighting,
    /// Sensor noise, vibration and motion blur.
    pub effects: CameraEffects,
    /// Seed of the scene's textures and landmarks (defaults to the run's seed).
    pub scene_seed: Option<u64>,
    /// Trees, poles, a building and fences beyond the barriers.
    pub landmarks: bool,
}

impl Default for CameraFile {
    fn default() -> Self {
        let p = CameraParams::default();
        CameraFile {
            width: p.width,
            height: p.height,
            fov_deg: p.fov_deg,
            rate_hz: p.rate_hz,
            mount: p.mount,
            backend: p.backend,
            lighting: Lighting::default(),
            effects: CameraEffects::default(),
            scene_seed: None,
            landmarks: true,
        }
    }
}

impl CameraFile {
    /// The camera parameters.
    pub fn params(&self) -> CameraParams {
        CameraParams {
            width: self.width,
            height: self.height,
            fov_deg: self.fov_deg,
            rate_hz: self.rate_hz,
            mount: self.mount,
            backend: self.backend,
            ..CameraParams::default()
        }
    }

    /// The scene of a run with seed `run_seed`.
    pub fn scene(&self, run_seed: u64) -> SceneParams {
        SceneParams {
            seed: self.scene_seed.unwrap_or(run_seed),
            landmarks: self.landmarks,
            ..SceneParams::default()
        }
    }
}

fn default_seed() -> u64 {
    1
}

/// The start position, relative to the start/finish line.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StartFile {
    /// Distance from the line, metres along the driving direction (negative: behind it).
    pub offset_m: f64,
    /// Lateral offset from the centreline, metres (positive left of the driving direction).
    pub lateral_m: f64,
    /// Lateral offset as a share of the half-width where the car starts (positive left, below
    /// 1 in size), instead of `lateral_m`: the same place relative to the edges on any track.
    pub lateral_fraction: Option<f64>,
    /// Initial forward speed, m/s.
    pub speed_mps: f64,
    /// Heading relative to the driving direction, degrees (positive: turned left).
    pub heading_deg: f64,
}

impl StartFile {
    /// The lateral offset in metres where the track's half-width is `half_width`.
    pub fn lateral_at(&self, half_width: f64) -> f64 {
        self.lateral_fraction
            .map_or(self.lateral_m, |f| f * half_width)
    }
}

impl Default for StartFile {
    fn default() -> Self {
        StartFile {
            offset_m: -2.0,
            lateral_m: 0.0,
            lateral_fraction: None,
            speed_mps: 0.0,
            heading_deg: 0.0,
        }
    }
}

/// The MPPI controller's settings.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerFile {
    /// Control rate, Hz.
    pub rate_hz: f64,
    /// Whether the state handed to MPPI is carried forward with the IMU to the time its command
    /// takes effect (the estimate's age plus `latency.controller_ms`), as the paper's stack did;
    /// `false` plans from the state as it arrived.
    pub predict_to_effect: bool,
    /// The sampler and optimiser.
    pub mppi: MppiConfig,
    /// Weights of the running cost.
    pub costs: CostWeights,
    /// State feedback along the plan between optimisations (off by default).
    pub feedback: stack::FeedbackConfig,
    /// Recovery from a standstill across the track (on by default; with `planning_map: global`
    /// only, since it needs the schematic map's driving direction).
    pub recovery: crate::runner::RecoveryConfig,
    /// Planning model file (identified single-track parameters), relative to the scenario;
    /// defaults to the model shipped in `vehicles/`.
    pub model: Option<PathBuf>,
    /// Standard deviation of a slowly wandering offset added to the steering command (1 s time
    /// constant), for off-centre views in data collection; 0 for none.
    pub steering_dither: f64,
    /// What MPPI plans on: `global` (the schematic map at the estimated pose) or `direct` (the
    /// perception output in the car's frame, with the true velocities, as the paper compared).
    pub planning_map: PlanningMap,
}

/// What MPPI plans on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanningMap {
    /// The schematic map at the estimated pose.
    #[default]
    Global,
    /// The perception output, egocentric.
    Direct,
}

impl Default for ControllerFile {
    fn default() -> Self {
        ControllerFile {
            rate_hz: 50.0,
            predict_to_effect: true,
            mppi: MppiConfig::default(),
            costs: CostWeights::default(),
            feedback: stack::FeedbackConfig::default(),
            recovery: crate::runner::RecoveryConfig::default(),
            model: None,
            steering_dither: 0.0,
            planning_map: PlanningMap::Global,
        }
    }
}

/// The speed objective: exactly one of `target_speed_mps` or `race`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectiveFile {
    /// Drive at this speed, m/s (squared-difference cost).
    #[serde(default)]
    pub target_speed_mps: Option<f64>,
    /// Race mode: the absolute-difference cost against a speed above reach, m/s (the paper: 25).
    #[serde(default)]
    pub race: Option<f64>,
}

/// Where the controller's state estimate comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimationMode {
    /// The simulator's true state, with optional noise (the GPS-based baseline).
    GroundTruth,
    /// The paper's particle filter on IMU, wheel speeds and the perceived local cost map.
    ParticleFilter,
}

/// Where the particle filter's local cost maps come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PerceptionMode {
    /// The true local map from the true pose, degraded as `oracle` says.
    #[default]
    Oracle,
    /// A cost-map network (`onnx.model`) run on the camera's frames.
    Onnx,
}

/// The network of `onnx` perception.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OnnxFile {
    /// The ONNX model, relative to the scenario file.
    pub model: Option<PathBuf>,
}

/// The perception source.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PerceptionFile {
    /// Which source.
    pub mode: PerceptionMode,
    /// Degradations of the oracle.
    pub oracle: crate::perception::OracleFile,
    /// The network, for `mode: onnx`.
    pub onnx: OnnxFile,
}

/// A guard (off by default, so the paper's filter is what is tested) that keeps image updates
/// carrying no information out of the filter: the map of a frame that is black, frozen (the very
/// bytes of the frame before) or saturated, and a map that fits none of the particles (a
/// network's confident answer to a frame it cannot read). The filter goes on with the IMU and
/// the wheel speeds meanwhile.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImageGuardFile {
    /// Whether the guard acts.
    pub enabled: bool,
    /// A frame whose mean value is below this fraction of full scale is black.
    pub black_level: f64,
    /// A frame with more than this fraction of its values at full scale is saturated.
    pub saturated_fraction: f64,
    /// A map whose best particle differs from it by more than this mean absolute difference
    /// (cost units, 0 to 1) fits no pose the filter holds.
    pub max_best_difference: f64,
}

impl Default for ImageGuardFile {
    fn default() -> Self {
        ImageGuardFile {
            enabled: false,
            black_level: 0.05,
            saturated_fraction: 0.5,
            max_best_difference: 0.25,
        }
    }
}

/// Settings of the estimator.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimationFile {
    /// Which estimator.
    pub mode: EstimationMode,
    /// Rate of the estimate, Hz.
    pub rate_hz: f64,
    /// Ground truth: white noise on position, m.
    pub position_noise_m: f64,
    /// Ground truth: white noise on heading, rad.
    pub heading_noise_rad: f64,
    /// Ground truth: white noise on velocities, m/s.
    pub velocity_noise_mps: f64,
    /// Particle filter: its settings.
    pub particle_filter: stack::pf::ParticleFilterConfig,
    /// Particle filter: rate of the measurement update (camera frames), Hz.
    pub measurement_hz: f64,
    /// Particle filter: rate of resampling, Hz.
    pub resample_hz: f64,
    /// Particle filter: where its local cost maps come from.
    pub perception: PerceptionFile,
    /// Particle filter: the optional guard against image updates that carry no information.
    pub image_guard: ImageGuardFile,
    /// Scoring: the estimate counts as initialised once its error stays below this ...
    pub converged_m: f64,
    /// Scoring: ... for this long, s.
    pub converged_for_s: f64,
    /// Scoring: it must do so within this many seconds, else it failed to initialise.
    pub init_window_s: f64,
    /// Scoring: after initialising, the estimator is losing the car while its estimate is off
    /// the track's surface, or further from the truth than this fraction of the local track
    /// width (0.5: half a track width) ...
    pub lost_width_fraction: f64,
    /// Scoring: ... and lost once that has lasted this long, s.
    pub lost_after_s: f64,
    /// Scoring: after a fault ends, the estimator has recovered once its error stays within
    /// this ...
    pub recovered_m: f64,
    /// Scoring: ... for this long, s (the recovery time is when that stretch began).
    pub recovered_for_s: f64,
}

impl Default for EstimationFile {
    fn default() -> Self {
        EstimationFile {
            mode: EstimationMode::GroundTruth,
            // The default controller rate (50 Hz, 1 / mppi.dt): the estimate is computed when
            // the controller reads it; a scenario with another plan step sets both.
            rate_hz: 50.0,
            position_noise_m: 0.0,
            heading_noise_rad: 0.0,
            velocity_noise_mps: 0.0,
            particle_filter: stack::pf::ParticleFilterConfig::default(),
            measurement_hz: 20.0,
            resample_hz: 5.0,
            perception: PerceptionFile::default(),
            image_guard: ImageGuardFile::default(),
            converged_m: 1.0,
            converged_for_s: 1.0,
            init_window_s: 10.0,
            lost_width_fraction: 0.5,
            lost_after_s: 1.0,
            recovered_m: 1.0,
            recovered_for_s: 1.0,
        }
    }
}

/// What a crash does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrashPolicy {
    /// The first crash ends the run (and fails it).
    #[default]
    End,
    /// Crashes are counted and the run goes on (it fails if any happened).
    Count,
}

/// Outputs of a run.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputFile {
    /// Directory under which `<name>/` is written, relative to the working directory.
    pub dir: PathBuf,
    /// Write the CSV trace.
    pub trace: bool,
    /// Rate of the trace, Hz.
    pub trace_hz: f64,
    /// Write the trajectory PNG.
    pub plot: bool,
    /// Save the camera frames as PNGs under `<name>/frames/` with a contact sheet.
    pub save_frames: bool,
    /// Save every n-th frame.
    pub frames_every: u32,
    /// Record the run into `<name>/run.mcap` (MCAP in Foxglove's schemas; `rally replay`
    /// reads it).
    pub record: bool,
}

impl Default for OutputFile {
    fn default() -> Self {
        OutputFile {
            dir: PathBuf::from("results"),
            trace: true,
            trace_hz: 50.0,
            plot: true,
            save_frames: false,
            frames_every: 1,
            record: false,
        }
    }
}

/// Where a scenario's track comes from: a track file (relative to the scenario file), or the
/// track generator (`track: { generate: { seed: 7 } }`; tracks/README.md).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum TrackSource {
    /// A track file.
    File(PathBuf),
    /// A generated track.
    Generated {
        /// The generator's settings.
        generate: GenerateFile,
    },
}

/// The track generator's settings in a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GenerateFile {
    /// The seed: the same seed, the same track.
    pub seed: u64,
    /// Length of the centreline, m.
    #[serde(default = "default_generated_length")]
    pub length_m: f64,
    /// Narrowest and widest track, m.
    #[serde(default = "default_generated_width")]
    pub width_m: [f64; 2],
    /// How twisty, 0 to 1.
    #[serde(default = "default_generated_twist")]
    pub twist: f64,
}

fn default_generated_length() -> f64 {
    tracks::generate::GenerateSpec::default().length_m
}
fn default_generated_width() -> [f64; 2] {
    tracks::generate::GenerateSpec::default().width_m
}
fn default_generated_twist() -> f64 {
    tracks::generate::GenerateSpec::default().twist
}

impl GenerateFile {
    /// The generator's spec.
    pub fn spec(&self) -> tracks::generate::GenerateSpec {
        tracks::generate::GenerateSpec {
            seed: self.seed,
            length_m: self.length_m,
            width_m: self.width_m,
            twist: self.twist,
        }
    }
}

impl<'de> Deserialize<'de> for TrackSource {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        // By hand rather than untagged, so that a wrong entry gets a message that says what is
        // accepted and names the field inside `generate`.
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Generated {
            generate: GenerateFile,
        }
        match serde_yaml::Value::deserialize(d)? {
            serde_yaml::Value::String(s) => Ok(TrackSource::File(PathBuf::from(s))),
            v @ serde_yaml::Value::Mapping(_) => serde_yaml::from_value::<Generated>(v)
                .map(|g| TrackSource::Generated {
                    generate: g.generate,
                })
                .map_err(|e| D::Error::custom(format!("a generated track: {e}"))),
            _ => Err(D::Error::custom(
                "give a track file (a path) or `generate: { seed: N, length_m, width_m, twist }`",
            )),
        }
    }
}
