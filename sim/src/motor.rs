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

    /// Splits a throttle command in [-1, 1] into a signed drive command (negative: reverse)
    /// and a brake command in [0, 1], given the car's forward speed over the ground: a negative
    /// command brakes while the car rolls forward and drives backwards from (near) standstill.
    pub fn split(&self, throttle: f32, forward_speed: f32) -> (f32, f32) {
        let p = &self.p;
        // Reverse from (near) standstill to its own top speed backwards; a car sliding backwards
        // faster than that brakes, and a negative threshold means no reverse at all.
        let reversing = p.reverse_below_speed >= 0.0
            && forward_speed < p.reverse_below_speed as f32
            && forward_speed > -(p.reverse_no_load_speed as f32);
        if throttle >= 0.0 || reversing {
            (throttle, 0.0)
        } else {
            (0.0, -throttle)
        }
    }

    /// Drive torque at EACH rear wheel (open differential: equal split), N m, for a drive
    /// command in [-1, 1] (negative: reverse, see [`Motor::split`]) and the mean rear-wheel
    /// surface speed. Falls linearly with speed to zero at the no-load speed, like a DC motor;
    /// coasting drag when the throttle is released.
    pub fn drive_torque(&self, throttle: f32, rear_surface_speed: f32, rear_omega: f32) -> f32 {
        let p = &self.p;
        let drive = if throttle > 0.0 {
            let falloff = (1.0 - rear_surface_speed / p.no_load_speed as f32).clamp(0.0, 1.0);
            p.max_torque as f32 * throttle * falloff
        } else if throttle < 0.0 {
            let falloff =
                (1.0 + rear_surface_speed / p.reverse_no_load_speed as f32).clamp(0.0, 1.0);
            p.max_torque as f32 * p.reverse_torque_share as f32 * throttle * falloff
        } else {
            -p.coast_drag as f32 * rear_omega
        };
        0.5 * drive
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
