//! The closed loop: one deterministic scheduler on integer physics ticks that runs
//! `sense -> estimate -> plan -> actuate -> physics`, with modelled latencies in simulated time
//! and the wall-clock cost of every stage measured apart from the simulation.

mod clock;
mod closed_loop;
mod delay;
mod egocentric;
mod estimator;
mod fault_state;
mod stage_timer;

pub use clock::Rate;
pub use closed_loop::{ClosedLoop, Outcome, RunResult, TraceRow};
pub use delay::DelayLine;
pub use egocentric::{egocentric_map, relative_pose};
pub use estimator::{FilterEstimator, GroundTruthEstimator};
pub use fault_state::FaultState;
pub use stage_timer::{Stage, StageTimer};
