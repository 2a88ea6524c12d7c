//! Plain-data messages shared by the rally simulator, the driving stack and the harness.
//!
//! Every sensor message carries the simulated time at which it is valid ([`SimTime`]). The crate
//! depends on nothing of ours, so both `sim` and `stack` can use it without seeing each other.
//!
//! Conventions (see the project's DESIGN.md): SI units and radians; map frame x, y on the ground,
//! z up, heading counter-clockwise from +x; body frame x forward, y left, z up.
#![deny(missing_docs)]

mod camera;
mod control;
mod seed;
mod sensors;
mod state;
mod time;

pub use camera::CameraFrame;
pub use control::Control;
pub use seed::{derive_seed, SplitMix64};
pub use sensors::{ImuSample, WheelSpeeds};
pub use state::{Pose2, VehicleState};
pub use time::SimTime;
