use serde::{Deserialize, Serialize};

/// A normalised actuator command.
///
/// `steering` in [-1, 1], positive turns left, +-1 is the full steering lock at the front wheels;
/// `throttle` in [-1, 1], positive drives the rear wheels, negative brakes all four.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Control {
    /// Normalised steering command, positive left.
    pub steering: f64,
    /// Normalised throttle (positive) or brake (negative) command.
    pub throttle: f64,
}

impl Control {
    /// A command clamped to the valid range [-1, 1] on both channels.
    pub fn clamped(self) -> Self {
        Control {
            steering: self.steering.clamp(-1.0, 1.0),
            throttle: self.throttle.clamp(-1.0, 1.0),
        }
    }
}
