use super::Dynamics;
use crate::fastmath;
use crate::{LaneControl, LaneState, ModelControl, ModelState, LANES};
use serde::{Deserialize, Serialize};

/// Gravity, m/s^2.
const G: f32 = 9.81;

/// Parameters of the single-track ("bicycle") model with a combined-slip tyre model of the same
/// form as the simulator's. They are identified from driving data (`rally identify`), not
/// hand-tuned; see [`crate::identify`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingleTrackParams {
    /// Mass, kg.
    pub mass: f32,
    /// Yaw inertia, kg m^2.
    pub yaw_inertia: f32,
    /// Centre of mass to front axle, m.
    pub lf: f32,
    /// Centre of mass to rear axle, m.
    pub lr: f32,
    /// Height of the centre of mass (longitudinal load transfer), m.
    pub cg_height: f32,
    /// Friction coefficient of the surface the model plans for.
    pub mu: f32,
    /// Tyre stiffness factor B (per radian of slip angle).
    pub tire_b: f32,
    /// Tyre shape factor C.
    pub tire_c: f32,
    /// Force of a spinning or locked tyre as a share of its peak (friction falls past the peak).
    pub slide_ratio: f32,
    /// Slip ratio of a spinning or locked wheel: sets how its sliding force splits between
    /// the longitudinal and lateral directions.
    pub spin_slip: f32,
    /// Drive force at standstill and full throttle, N.
    pub drive_force: f32,
    /// Speed at which the drive force falls to zero, m/s.
    pub no_load_speed: f32,
    /// Brake force at full brake, N.
    pub brake_force: f32,
    /// Share of the brake force on the front axle.
    pub brake_front_share: f32,
    /// Quadratic drag, N per (m/s)^2.
    pub drag: f32,
    /// Steering angle at a command of +-1, rad.
    pub max_steer: f32,
    /// Steering servo rate, normalised units per second.
    pub steer_rate: f32,
    /// Internal integration substeps per model step (keeps the stiff tyre dynamics stable).
    pub substeps: u32,
}

impl SingleTrackParams {
    /// A first guess from the car's nominal geometry, the starting point of identification.
    pub fn nominal() -> Self {
        SingleTrackParams {
            mass: 23.9,
            yaw_inertia: 1.25,
            lf: 0.31,
            lr: 0.26,
            cg_height: 0.14,
            mu: 0.9,
            tire_b: 10.0,
            tire_c: 1.5,
            slide_ratio: 0.8,
            spin_slip: 0.3,
            drive_force: 300.0,
            no_load_speed: 28.0,
            brake_force: 200.0,
            brake_front_share: 0.6,
            drag: 0.02,
            max_steer: 21f32.to_radians(),
            steer_rate: 11.0,
            substeps: 2,
        }
    }
}

/// The single-track model: planar rigid body, one tyre per axle with the magic formula on the
/// slip angle, rear drive force that falls with speed, friction circle on the rear tyre,
/// longitudinal load transfer, quadratic drag and a rate-limited steering servo.
#[derive(Debug, Clone)]
pub struct SingleTrack {
    /// The parameters.
    pub p: SingleTrackParams,
}

/// Reciprocals of the parameters the step divides by.
#[derive(Debug, Clone, Copy)]
struct Reciprocals {
    mass: f32,
    yaw_inertia: f32,
    wheelbase: f32,
    no_load_speed: f32,
}

/// Speed below which slip angles are computed against this floor (keeps the tyre equations
/// well conditioned at standstill).
const LOW_SPEED: f32 = 1.5;

impl SingleTrack {
    /// A model with these parameters.
    pub fn new(p: SingleTrackParams) -> Self {
        SingleTrack { p }
    }

    /// The reciprocals the step divides by, computed once a call: a vector division costs
    /// several multiplications, and the lanes would otherwise divide by constants every substep.
    #[inline(always)]
    fn reciprocals(&self) -> Reciprocals {
        let p = &self.p;
        Reciprocals {
            mass: 1.0 / p.mass,
            yaw_inertia: 1.0 / p.yaw_inertia,
            wheelbase: 1.0 / (p.lf + p.lr),
            no_load_speed: 1.0 / p.no_load_speed,
        }
    }

    #[inline(always)]
    fn derivatives(&self, s: &ModelState, u: ModelControl, inv: Reciprocals) -> [f32; 4] {
        let p = &self.p;
        let delta = s.steer * p.max_steer;
        let inv_vx = 1.0 / s.vx.abs().max(LOW_SPEED);
        // Longitudinal forces: drive at the rear, brakes on both axles (against the motion).
        let thr = u.throttle;
        let drive = p.drive_force * thr.max(0.0) * (1.0 - s.vx * inv.no_load_speed).clamp(0.0, 1.0);
        let brake = p.brake_force * (-thr).max(0.0) * (s.vx / 0.5).clamp(-1.0, 1.0);
        let fx_f = -brake * p.brake_front_share;
        let fx_r = drive - brake * (1.0 - p.brake_front_share);
        // Loads with longitudinal transfer from the previous acceleration estimate (drive).
        let fz_f = (p.mass * G * p.lr - (fx_f + fx_r) * p.cg_height) * inv.wheelbase;
        let fz_r = p.mass * G - fz_f;
        let alpha_f = fastmath::atan((s.vy + p.lf * s.yaw_rate) * inv_vx) - delta;
        let alpha_r = fastmath::atan((s.vy - p.lr * s.yaw_rate) * inv_vx);
        // C atan(B alpha) stays within C pi / 2 < pi for the shape factors the model allows.
        let shape = |alpha: f32| fastmath::sin_pi(p.tire_c * fastmath::atan(p.tire_b * alpha));
        let cap_f = (p.mu * fz_f).max(0.0);
        let cap_r = (p.mu * fz_r).max(0.0);
        // Friction circle: longitudinal force uses up the tyre's lateral capacity. A demand above
        // the peak spins (or locks) the wheel: the tyre then slides at a lower force and has no
        // lateral grip left, which is what power oversteer is.
        let (fx_r, fy_r) = self.tyre(fx_r, cap_r, alpha_r, shape(alpha_r));
        let (fx_f, fy_f) = self.tyre(fx_f, cap_f, alpha_f, shape(alpha_f));
        // |delta| <= max_steer < pi: no range reduction needed.
        let (sd, cd) = fastmath::sin_cos_pi(delta);
        let drag = p.drag * s.vx * s.vx.abs();
        let ax = (fx_r + fx_f * cd - fy_f * sd - drag) * inv.mass + s.vy * s.yaw_rate;
        let ay = (fy_r + fy_f * cd + fx_f * sd) * inv.mass - s.vx * s.yaw_rate;
        let yaw_acc = (p.lf * (fy_f * cd + fx_f * sd) - p.lr * fy_r) * inv.yaw_inertia;
        [ax, ay, yaw_acc, 0.0]
    }
}

impl SingleTrack {
    /// Longitudinal and lateral force of a tyre with peak force `cap`, slip angle `alpha`
    /// (`shape` = the magic formula at it) and a demanded longitudinal force `fx`.
    ///
    /// Within the peak the friction circle holds: the longitudinal force is delivered and the
    /// rest of the circle is available laterally. A demand above the peak spins (or locks) the
    /// wheel: the tyre slides at `slide_ratio` of its peak, the force pointing along the slip
    /// vector (`spin_slip`, tan alpha), as in the combined-slip model, which is what lets the rear
    /// step out under power without losing all its side force.
    #[inline(always)]
    fn tyre(&self, fx: f32, cap: f32, alpha: f32, shape: f32) -> (f32, f32) {
        // Both cases computed, then selected: a branch here would keep the lanes scalar.
        let lateral_cap = (cap * cap - fx * fx).max(0.0).sqrt();
        let f = cap * self.p.slide_ratio;
        let k = self.p.spin_slip;
        let t = alpha; // tan(alpha) ~ alpha over the slip angles that matter here
        let inv = 1.0 / (k * k + t * t).sqrt();
        let sliding = fx.abs() > cap;
        let long = if sliding {
            (f * k * inv).copysign(fx)
        } else {
            fx
        };
        let lat = if sliding {
            -f * t * inv
        } else {
            -lateral_cap * shape
        };
        (long, lat)
    }

    /// One explicit Euler substep of `h` seconds.
    #[inline(always)]
    fn substep(&self, s: &mut ModelState, u: ModelControl, h: f32, inv: Reciprocals) {
        let max_step = self.p.steer_rate * h;
        s.steer += (u.steering - s.steer).clamp(-max_step, max_step);
        let [ax, ay, yaw_acc, _] = self.derivatives(s, u, inv);
        // Wrapped first, so that sine and cosine need no range reduction of their own.
        let yaw = fastmath::wrap_pi(s.yaw);
        let (sy, cy) = fastmath::sin_cos_pi(yaw);
        s.x += (s.vx * cy - s.vy * sy) * h;
        s.y += (s.vx * sy + s.vy * cy) * h;
        s.yaw = fastmath::wrap_pi(yaw + s.yaw_rate * h);
        s.vx += ax * h;
        s.vy += ay * h;
        s.yaw_rate += yaw_acc * h;
    }
}

impl Dynamics for SingleTrack {
    #[inline(always)]
    fn step(&self, s: &mut ModelState, u: ModelControl, dt: f32) {
        let n = self.p.substeps.max(1);
        let h = dt / n as f32;
        let inv = self.reciprocals();
        for _ in 0..n {
            self.substep(s, u, h, inv);
        }
    }

    #[inline(always)]
    fn step_lanes(&self, states: &mut LaneState, u: &LaneControl, dt: f32) {
        let n = self.p.substeps.max(1);
        let h = dt / n as f32;
        let inv = self.reciprocals();
        // Substeps outside, lanes inside: the innermost loop is the one that vectorises.
        for _ in 0..n {
            for i in 0..LANES {
                let mut s = states.get(i);
                self.substep(&mut s, u.get(i), h, inv);
                states.set(i, s);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_line_acceleration_and_steady_turn_direction() {
        let m = SingleTrack::new(SingleTrackParams::nominal());
        let mut s = ModelState::default();
        for _ in 0..100 {
            m.step(
                &mut s,
                ModelControl {
                    steering: 0.0,
                    throttle: 1.0,
                },
                0.02,
            );
        }
        assert!(s.vx > 5.0 && s.vx < 20.0, "vx after 2 s: {}", s.vx);
        assert!(s.y.abs() < 1e-4 && s.yaw.abs() < 1e-5);
        let mut s = ModelState {
            vx: 5.0,
            ..Default::default()
        };
        for _ in 0..50 {
            m.step(
                &mut s,
                ModelControl {
                    steering: 0.5,
                    throttle: 0.2,
                },
                0.02,
            );
        }
        assert!(
            s.yaw_rate > 0.5,
            "a left command turns left: {}",
            s.yaw_rate
        );
        // Lateral acceleration is bounded by mu * g.
        assert!(s.vx * s.yaw_rate < 0.9 * 9.81 * 1.15);
    }
}
