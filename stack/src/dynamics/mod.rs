//! Planning models: how a state moves under a command over one step.

mod single_track;

pub use single_track::{SingleTrack, SingleTrackParams};

use crate::{ModelControl, ModelState};

/// A dynamics model for MPPI rollouts. Implementations are pure functions of their parameters,
/// so rollouts can run on any thread in any order.
pub trait Dynamics: Sync {
    /// Advances `state` by `dt` seconds under `u` (already within the command limits).
    fn step(&self, state: &mut ModelState, u: ModelControl, dt: f32);
}
