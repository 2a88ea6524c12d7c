//! Running costs for MPPI.

mod map_view;
mod paper_cost;

pub use map_view::MapView;
pub use paper_cost::{CostWeights, PaperCost, SpeedObjective};

use crate::{ModelControl, ModelState};

/// A running cost, evaluated on the state the dynamics produced at step `t` of a rollout.
pub trait Cost: Sync {
    /// Cost of being in `state` after applying `u` at step `t` (0-based) of the horizon.
    fn running(&self, state: &ModelState, u: ModelControl, t: usize) -> f32;
}
