//! The planning model a controller is built with, chosen at run time (`controller.model`).

use super::{Dynamics, NeuralDynamics, SingleTrack};
use crate::{LaneControl, LaneState, ModelControl, ModelState};

/// One of the planning models. The choice is made once per call, outside the lanes, so the
/// rollout kernel stays as tight as with a single model type.
#[derive(Debug, Clone)]
pub enum PlanningModel {
    /// The identified single-track model.
    SingleTrack(SingleTrack),
    /// The learned 6-32-32-4 network.
    Network(Box<NeuralDynamics>),
}

impl Dynamics for PlanningModel {
    #[inline(always)]
    fn step(&self, state: &mut ModelState, u: ModelControl, dt: f32) {
        match self {
            PlanningModel::SingleTrack(m) => m.step(state, u, dt),
            PlanningModel::Network(m) => m.step(state, u, dt),
        }
    }

    #[inline(always)]
    fn step_lanes(&self, states: &mut LaneState, u: &LaneControl, dt: f32) {
        match self {
            PlanningModel::SingleTrack(m) => m.step_lanes(states, u, dt),
            PlanningModel::Network(m) => m.step_lanes(states, u, dt),
        }
    }
}
