use crate::MotorParams;

/// The drive motor and brakes: torque at each wheel for a throttle command.
#[derive(Debug, Clone)]
pub struct Motor {
    p: MotorParams,
}

impl Motor {
    /// A motor with these parameters.
    pub fn new(p: MotorParams) -> Self {
        Motor { p }
    }

    /// Drive torque at EACH rear wheel (open differential: equal split), N m, for throttle in
    /// [0, 1] and the mean rear-wheel surface speed. Falls linearly with speed to zero at the
    /// no-load speed, like a DC motor; coasting drag when the throttle is released.
    pub fn drive_torque(&self, throttle: f32, rear_surface_speed: f32, rear_omega: f32) -> f32 {
        let thr = throttle.max(0.0);
        let falloff = (1.0 - rear_surface_speed / self.p.no_load_speed as f32).clamp(0.0, 1.0);
        let drive = self.p.max_torque as f32 * thr * falloff;
        let coast = if thr <= 0.0 {
            -self.p.coast_drag as f32 * rear_omega
        } else {
            0.0
        };
        0.5 * (drive + coast)
    }

    /// Brake torque magnitude at one wheel (front or rear), N m, for a brake command in [0, 1].
    pub fn brake_torque(&self, brake: f32, front: bool) -> f32 {
        let share = if front {
            self.p.brake_front_share
        } else {
            1.0 - self.p.brake_front_share
        };
        brake.clamp(0.0, 1.0) * self.p.max_brake_torque as f32 * share as f32 * 0.5
    }
}
