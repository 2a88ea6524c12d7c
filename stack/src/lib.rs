//! The driving stack under test: the particle filter, the MPPI controller, its dynamics models
//! and running costs, and the identification of a dynamics model from driving data.
//!
//! The controller is one composition of three parts, each behind a trait (after MPPI-Generic):
//! [`Dynamics`], [`Cost`] and [`Sampler`]; `Mppi<SingleTrack, PaperCost, GaussianSampler>` is the
//! paper's controller. The stack sees only messages and a map: it depends on `msgs` and `tracks`,
//! never on the simulator.
#![deny(missing_docs)]

pub mod cornering_limit;
pub mod cost;
pub mod dynamics;
mod fastmath;
mod forward;
pub mod identify;
mod lanes;
mod model_state;
mod mppi;
mod padded_map;
pub mod perception;
pub mod pf;
mod sampling;
pub mod simd;
pub mod tracking;

pub use cost::{AlignObjective, Cost, CostWeights, PaperCost, SpeedObjective};
pub use dynamics::{Dynamics, NeuralDynamics, PlanningModel, SingleTrack, SingleTrackParams};
pub use forward::ImuForward;
pub use lanes::{LaneControl, LaneState, LANES};
pub use model_state::{ModelControl, ModelState};
pub use mppi::{Mppi, MppiConfig, MppiError, MppiPreview, MppiStats};
pub use sampling::{GaussianSampler, Sampler};
pub use tracking::{FeedbackConfig, TrackingPlan};
