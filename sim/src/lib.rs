//! The rally vehicle simulator: a rapier3d world built from a track, a 1:5-scale rally car with
//! ray-cast suspension, a combined-slip tyre model and wheel-spin states, and its sensors.
//!
//! The simulator knows nothing of the driving stack: it takes [`msgs::Control`] commands and
//! produces [`msgs`] sensor messages and the true state for scoring.
//!
//! Inside this crate the math is rapier's own glam types (no conversion on the hot path); the
//! public interface speaks `msgs` types in f64.
#![deny(missing_docs)]

pub mod camera;
mod crash;
mod imu;
mod motor;
mod params;
mod sensor_faults;
mod simulator;
mod tire;
mod vehicle;
mod world;

pub use crash::{CrashEvent, CrashKind};
pub use imu::ImuModel;
pub use motor::Motor;
pub use params::{
    ChassisParams, ImuParams, MotorParams, SteeringParams, SuspensionParams, TireParams,
    VehicleParams,
};
pub use sensor_faults::{SensorFaultInjector, SensorFaults};
pub use simulator::{MudPatch, SimConfig, SimError, Simulator, TrueState};
pub use tire::{combined_slip_force, TireForce};
pub use world::TrackWorld;
