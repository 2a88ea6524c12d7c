//! Rollouts in lock-step: `LANES` model states side by side as structure-of-arrays, so that the
//! compiler turns each per-field loop into vector instructions.

use crate::{ModelControl, ModelState};

/// Rollouts advanced together.
pub const LANES: usize = 16;

/// `LANES` model states, one array per named slot.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LaneState {
    /// Map x, m.
    pub x: [f32; LANES],
    /// Map y, m.
    pub y: [f32; LANES],
    /// Heading, rad.
    pub yaw: [f32; LANES],
    /// Body-frame longitudinal velocity, m/s.
    pub vx: [f32; LANES],
    /// Body-frame lateral velocity, m/s.
    pub vy: [f32; LANES],
    /// Yaw rate, rad/s.
    pub yaw_rate: [f32; LANES],
    /// Normalised steering angle.
    pub steer: [f32; LANES],
    /// Roll, rad.
    pub roll: [f32; LANES],
}

/// `LANES` commands.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LaneControl {
    /// Steering commands.
    pub steering: [f32; LANES],
    /// Throttle commands.
    pub throttle: [f32; LANES],
}

impl LaneState {
    /// Every lane set to `s`.
    pub fn splat(s: &ModelState) -> Self {
        LaneState {
            x: [s.x; LANES],
            y: [s.y; LANES],
            yaw: [s.yaw; LANES],
            vx: [s.vx; LANES],
            vy: [s.vy; LANES],
            yaw_rate: [s.yaw_rate; LANES],
            steer: [s.steer; LANES],
            roll: [s.roll; LANES],
        }
    }

    /// Lane `i` as a model state.
    #[inline(always)]
    pub fn get(&self, i: usize) -> ModelState {
        ModelState {
            x: self.x[i],
            y: self.y[i],
            yaw: self.yaw[i],
            vx: self.vx[i],
            vy: self.vy[i],
            yaw_rate: self.yaw_rate[i],
            steer: self.steer[i],
            roll: self.roll[i],
        }
    }

    /// Sets lane `i`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, s: ModelState) {
        self.x[i] = s.x;
        self.y[i] = s.y;
        self.yaw[i] = s.yaw;
        self.vx[i] = s.vx;
        self.vy[i] = s.vy;
        self.yaw_rate[i] = s.yaw_rate;
        self.steer[i] = s.steer;
        self.roll[i] = s.roll;
    }
}

impl LaneControl {
    /// Lane `i` as a command.
    #[inline(always)]
    pub fn get(&self, i: usize) -> ModelControl {
        ModelControl {
            steering: self.steering[i],
            throttle: self.throttle[i],
        }
    }
}
