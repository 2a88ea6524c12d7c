//! Recording and replay. `rally run --record` writes `run.mcap`: the run's streams in
//! Foxglove's well-known schemas (camera frames, the frame tree, true and estimated poses, the
//! particle cloud, local cost maps, the track and MPPI's paths), the raw sensor samples, the
//! trace and the events, stamped with simulated time, plus the estimator's inputs tick by tick.
//! `rally replay` feeds those inputs to the filter again, with the recorded settings (the very
//! estimates, bit for bit) or with another network, particle count or perception source.

mod recorder;
mod recording;
mod replay;
pub mod topics;

pub use recorder::{RecordFigures, Recorder};
pub use recording::Recording;
pub use replay::{recorded_scenario, recordings_under, replay, ReplayResult};
