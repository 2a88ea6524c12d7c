//! The closed loop: one deterministic scheduler on integer physics ticks that runs
//! `sense -> estimate -> plan -> actuate -> physics`, with modelled latencies in simulated time
//! and the wall-clock cost of every stage measured apart from the simulation. The stages whose
//! output is due later than their input (MPPI; the camera and perception) are tasks that may run
//! on their own threads meanwhile ([`PipelinedStage`]): what they compute never depends on it.

mod clock;
mod closed_loop;
mod delay;
mod egocentric;
mod estimator;
mod estimator_tick;
mod fault_state;
mod map_delivery;
mod pipeline;
mod planner_task;
mod recovery;
mod stage_timer;
mod threads;
mod vision_task;

pub use clock::Rate;
pub(crate) use closed_loop::{filter_stack, start_pose};
pub use closed_loop::{ClosedLoop, Outcome, RunResult, TraceRow};
pub use delay::DelayLine;
pub use egocentric::{egocentric_map, relative_pose};
pub use estimator::{FilterEstimator, GroundTruthEstimator};
pub use estimator_tick::{score_estimate, Arrival, DeliveredMap, EstimateTruth, EstimatorTick};
pub use fault_state::FaultState;
pub use map_delivery::{Delivered, MapDelivery};
pub use pipeline::{PipelinedStage, Task};
pub use planner_task::{Controller, PlanJob, PlanOutput, PlannerTask};
pub use recovery::{Recovery, RecoveryChange, RecoveryConfig, RecoveryEvent};
pub use stage_timer::{Stage, StageTimer};
pub use threads::{run_threads, set_run_threads, threads_per_run};
/// Rate of the wheel encoders, Hz.
pub const WHEEL_HZ: f64 = 70.0;

pub use vision_task::{
    FrameLook, MapFaults, MapScorer, Measurement, PerceiveJob, VisionJob, VisionOutput, VisionTask,
};
