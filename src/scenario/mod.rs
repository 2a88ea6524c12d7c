//! Scenario files: the YAML schema (every field documented in `scenarios/README.md`) and its
//! resolution into the typed settings the runner uses.

mod extends;
mod file;
pub(crate) mod generated_tracks;
mod load;
pub mod located;

pub use file::{
    CameraFile, ControllerFile, CrashPolicy, EstimationFile, EstimationMode, ExecutionFile,
    ImageGuardFile, LatencyFile, ObjectiveFile, OutputFile, PerceptionMode, PlanningMap,
    ScenarioFile, StartFile,
};
pub use file::{GenerateFile, TrackSource};
pub use load::Scenario;
