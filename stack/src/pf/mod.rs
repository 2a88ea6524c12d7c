//! The paper's particle filter: a SIR filter over (p_x, p_y, psi, v_x, v_y) propagated from the
//! IMU, weighted by the front wheels' speed and by how well each particle's slice of the
//! schematic map matches the perceived local cost map.

mod config;
mod filter;
mod frame_poses;
mod image_likelihood;

pub use config::{
    ImageWindow, InitMode, InitSpec, ParticleFilterConfig, WheelContext, WheelLockGate, WheelModel,
    WindowBounds,
};
pub use filter::{Estimate, ParticleFilter, UpdateCounts};
pub use frame_poses::{FramePoses, FrameScore};
pub use image_likelihood::{gather_is_faster, mean_abs_difference, MapPatch};
