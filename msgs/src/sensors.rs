use crate::SimTime;
use serde::{Deserialize, Serialize};

/// One IMU sample in the body frame (x forward, y left, z up).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ImuSample {
    /// Time of validity.
    pub stamp: SimTime,
    /// Specific force (acceleration minus gravity) in m/s^2; at rest it reads +9.81 on z.
    pub accel: [f64; 3],
    /// Angular rate in rad/s about the body axes.
    pub gyro: [f64; 3],
}

/// Wheel speeds from the wheel encoders, as linear speeds at the tyre (omega * radius) in m/s.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct WheelSpeeds {
    /// Time of validity.
    pub stamp: SimTime,
    /// Front-left, front-right, rear-left, rear-right.
    pub speeds: [f64; 4],
}

impl WheelSpeeds {
    /// Mean of the two front wheels: the paper's wheel-speed measurement (rear wheels slip).
    pub fn front_mean(&self) -> f64 {
        0.5 * (self.speeds[0] + self.speeds[1])
    }
}
