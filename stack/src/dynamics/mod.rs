//! Planning models: how a state moves under a command over one step.

mod neural;
mod planning_model;
mod single_track;

pub use neural::{
    LayerFile, NetworkFileError, NeuralDynamics, NeuralDynamicsFile, ProvenanceValue, HIDDEN,
    NETWORK_FORMAT, NETWORK_INPUTS, NETWORK_OUTPUTS,
};
pub use planning_model::PlanningModel;
pub use single_track::{SingleTrack, SingleTrackParams};

use crate::{LaneControl, LaneState, ModelControl, ModelState, LANES};

/// A dynamics model for MPPI rollouts. Implementations are pure functions of their parameters,
/// so rollouts can run on any thread in any order.
pub trait Dynamics: Sync {
    /// Advances `state` by `dt` seconds under `u` (already within the command limits).
    fn step(&self, state: &mut ModelState, u: ModelControl, dt: f32);

    /// Advances `LANES` states in lock-step. The default steps each lane alone; models override
    /// it with a per-field form the compiler can vectorise. Must equal `step` lane by lane.
    #[inline(always)]
    fn step_lanes(&self, states: &mut LaneState, u: &LaneControl, dt: f32) {
        for i in 0..LANES {
            let mut s = states.get(i);
            self.step(&mut s, u.get(i), dt);
            states.set(i, s);
        }
    }
}
