use msgs::VehicleState;

/// The state a planning model propagates, with named slots (never bare indices).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ModelState {
    /// Map x, m.
    pub x: f32,
    /// Map y, m.
    pub y: f32,
    /// Heading, rad.
    pub yaw: f32,
    /// Body-frame longitudinal velocity, m/s.
    pub vx: f32,
    /// Body-frame lateral velocity, m/s (positive left).
    pub vy: f32,
    /// Yaw rate, rad/s.
    pub yaw_rate: f32,
    /// Steering angle at the wheels, normalised to [-1, 1].
    pub steer: f32,
    /// Roll angle, rad (models without roll leave it 0).
    pub roll: f32,
}

impl From<&VehicleState> for ModelState {
    fn from(s: &VehicleState) -> Self {
        ModelState {
            x: s.pose.x as f32,
            y: s.pose.y as f32,
            yaw: s.pose.yaw as f32,
            vx: s.vx as f32,
            vy: s.vy as f32,
            yaw_rate: s.yaw_rate as f32,
            steer: s.steering as f32,
            roll: s.roll as f32,
        }
    }
}

/// A normalised command as the models use it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ModelControl {
    /// Steering in [-1, 1], positive left.
    pub steering: f32,
    /// Throttle in [-1, 1], negative brakes.
    pub throttle: f32,
}
