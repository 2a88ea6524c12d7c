use crate::SimTime;
use serde::{Deserialize, Serialize};

/// A planar pose in the map frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose2 {
    /// Position x in metres.
    pub x: f64,
    /// Position y in metres.
    pub y: f64,
    /// Heading in radians, counter-clockwise from +x.
    pub yaw: f64,
}

/// The vehicle's state as the stack sees it: planar pose in the map frame, velocities in the
/// body frame. This is what estimators produce and controllers consume; the simulator's truth
/// carries the same fields plus what only a simulator knows.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleState {
    /// Time of validity.
    pub stamp: SimTime,
    /// Pose in the map frame.
    pub pose: Pose2,
    /// Longitudinal velocity in the body frame, m/s.
    pub vx: f64,
    /// Lateral velocity in the body frame (positive left), m/s.
    pub vy: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
    /// Roll angle, rad (positive right side down).
    pub roll: f64,
    /// The steering angle actually at the wheels, normalised like [`crate::Control::steering`].
    pub steering: f64,
}

impl VehicleState {
    /// Speed over ground, m/s.
    pub fn speed(&self) -> f64 {
        self.vx.hypot(self.vy)
    }

    /// Body slip angle beta = atan(v_y / |v_x|), radians (the paper's slip angle).
    pub fn body_slip(&self) -> f64 {
        if self.speed() < 0.5 {
            0.0
        } else {
            self.vy.atan2(self.vx.abs())
        }
    }
}
