//! Running costs for MPPI.

mod map_view;
mod paper_cost;

pub use map_view::MapView;
pub use paper_cost::{AlignObjective, CostWeights, PaperCost, SpeedObjective};

use crate::{LaneControl, LaneState, ModelControl, ModelState, LANES};

/// A running cost, evaluated on the state the dynamics produced at step `t` of a rollout.
pub trait Cost: Sync {
    /// Called once per optimisation with the state its rollouts start from, before any of them
    /// (a cost may judge the rollouts' states against it).
    #[inline(always)]
    fn start(&mut self, _x0: &ModelState) {}

    /// Cost of being in `state` after applying `u` at step `t` (0-based) of the horizon.
    fn running(&self, state: &ModelState, u: ModelControl, t: usize) -> f32;

    /// Adds the running cost of `LANES` states to `totals`. Must equal `running` lane by lane.
    #[inline(always)]
    fn running_lanes(
        &self,
        states: &LaneState,
        u: &LaneControl,
        t: usize,
        totals: &mut [f32; LANES],
    ) {
        for (i, total) in totals.iter_mut().enumerate() {
            *total += self.running(&states.get(i), u.get(i), t);
        }
    }
}
