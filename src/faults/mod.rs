//! Faults on a timeline: what a scenario breaks, when, and for how long.
//!
//! A fault is triggered at a simulated time, at a distance past the start line, in a given lap,
//! or when all of those it names hold; it then stays active for its duration (or to the end).
//! The runner applies the active faults to the camera, the sensors, the track, the stages'
//! latencies and the perception output.

mod file;
mod timeline;

pub use file::{
    CameraExposureParams, CameraGlareParams, CameraNoiseParams, CorruptMapParams, CorruptMode,
    FaultCommon, FaultFile, FaultKind, FaultSpec, ImuBiasParams, ImuNoiseParams, KidnapParams,
    KidnapTarget, LatencyParams, LatencyStage, MudParams, NoParams, RunStages, TriggerFile,
    WheelScaleParams,
};
pub use timeline::{Fault, FaultAction, FaultEvent, FaultTimeline, Trigger};
