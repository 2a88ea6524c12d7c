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
    /// Internal integration substeps per model step where one step would not do: below
    /// [`SingleTrack::one_step_speed`], where the tyres' lateral dynamics are fastest, and at
    /// walking pace or in reverse. Above that speed a step is one explicit Euler step.
    pub substeps: u32,
    /// Reverse, as the car's speed controller has it: a brake command below this forward speed
    /// (m/s) drives backwards instead (a negative value: no reverse). The car's, not identified:
    /// a scenario plans with its own `vehicle.motor.reverse_*`; files without it get the
    /// simulated car's value.
    #[serde(default = "default_reverse_below")]
    pub reverse_below: f32,
    /// Drive force in reverse at full command, as a share of `drive_force`.
    #[serde(default = "default_reverse_share")]
    pub reverse_share: f32,
    /// Backward speed at which the reverse drive force falls to zero, m/s.
    #[serde(default = "default_reverse_speed")]
    pub reverse_speed: f32,
}

/// The simulated car's reverse threshold (sim's `MotorParams::reverse_below_speed`).
fn default_reverse_below() -> f32 {
    0.3
}

/// The simulated car's reverse torque share.
fn default_reverse_share() -> f32 {
    0.5
}

/// The simulated car's reverse top speed.
fn default_reverse_speed() -> f32 {
    4.0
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
            reverse_below: default_reverse_below(),
            reverse_share: default_reverse_share(),
            reverse_speed: default_reverse_speed(),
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
    reverse_speed: f32,
    /// Rate at which the kinematic terms relax, 1/s: 1 / KINEMATIC_TAU, or 1 / h for substeps
    /// longer than that (explicit steps stay stable for any step length).
    kinematic_rate: f32,
}

/// Speed below which slip angles are computed against this floor (keeps the tyre equations
/// well conditioned at standstill).
const LOW_SPEED: f32 = 1.5;
/// Wheel speed over the ground below which the motion is the kinematic bicycle's alone: rolling
/// without slip, the yaw rate speed * tan(steer) / wheelbase. Between it and [`LOW_SPEED`] the
/// two blend.
///
/// Why: with the slip angles against a floor, a steered front tyre at a standstill sees the
/// full steering angle as its slip angle and pushes sideways with its whole grip, so the
/// dynamic model alone turns a car on the spot (about 18 rad/s^2 of yaw at full lock) and
/// brakes it (the tyre's force against the wheel's heading). MPPI then "turns" a car that
/// stands still by steering alone, and the real car never moves.
const KINEMATIC_SPEED: f32 = 0.5;
/// 1 / (LOW_SPEED - KINEMATIC_SPEED).
const INV_BLEND_SPAN: f32 = 1.0;
/// Time constant with which the kinematic model's lateral velocity and yaw rate follow the
/// steering, s (a few substeps; a longer substep relaxes in one step).
const KINEMATIC_TAU: f32 = 0.05;

/// Largest step times rate of the tyres' linearised lateral and yaw dynamics at which a model
/// step is one explicit Euler step. At h lambda <= 1 Euler's factor 1 - h lambda stays in
/// [0, 1): the step decays the way the dynamics do, without overshoot (2 is where it becomes
/// unstable, and between 1 and 2 it rings).
const ONE_STEP_RATE: f32 = 1.0;

impl SingleTrack {
    /// A model with these parameters.
    pub fn new(p: SingleTrackParams) -> Self {
        SingleTrack { p }
    }

    /// The forward speed from which a step of `dt` seconds is a single Euler step; below it
    /// (and at walking pace or in reverse) it is [`SingleTrackParams::substeps`] substeps.
    ///
    /// Why: the side slip and the yaw rate relax at rates of about C / (m v) and
    /// (lf^2 C_f + lr^2 C_r) / (I_z v), with C the tyres' cornering stiffness at their static
    /// loads (B C mu F_z, the magic formula's slope at zero slip). Both fall with speed, so the
    /// substeps that keep a 20 ms step stable near walking pace are wasted work at speed, where
    /// MPPI's rollouts spend nearly all their steps: one step there halves a rollout's model
    /// work. The threshold is where `dt` times the faster rate reaches [`ONE_STEP_RATE`]; it
    /// follows from the parameters, so a model identified for another car gets its own.
    ///
    /// Inlined: the lane step asks for it every step, and a call out of the vector kernel (to
    /// code built for the baseline instruction set) was 2.5% of an MPPI iteration.
    #[inline(always)]
    pub fn one_step_speed(&self, dt: f32) -> f32 {
        let p = &self.p;
        let wheelbase = p.lf + p.lr;
        let stiffness = |static_load: f32| p.tire_b * p.tire_c * p.mu * static_load;
        let c_f = stiffness(p.mass * G * p.lr / wheelbase);
        let c_r = stiffness(p.mass * G * p.lf / wheelbase);
        let lateral = (c_f + c_r) / p.mass;
        let yaw = (p.lf * p.lf * c_f + p.lr * p.lr * c_r) / p.yaw_inertia;
        // A threshold below LOW_SPEED changes nothing: the slip angles divide by the speed
        // floored there (so the rates stop growing), and `at_speed` asks for more speed anyway.
        dt * lateral.max(yaw) / ONE_STEP_RATE
    }

    /// The substeps of a step of `dt` that is not one Euler step: their count, their length, and
    /// the reciprocals with the kinematic terms relaxing within one substep at most.
    #[inline(always)]
    fn substeps_of(&self, dt: f32, inv: Reciprocals) -> (u32, f32, Reciprocals) {
        let n = self.p.substeps.max(1);
        let h = dt / n as f32;
        let inv = Reciprocals {
            kinematic_rate: inv.kinematic_rate.min(1.0 / h),
            ..inv
        };
        (n, h, inv)
    }

    /// Whether a step of `s` is one Euler step: at speed (no low-speed terms) and at or above
    /// `one_step_speed`.
    #[inline(always)]
    fn takes_one_step(&self, s: &ModelState, one_step_speed: f32) -> bool {
        self.at_speed(s) & (s.vx >= one_step_speed)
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
            reverse_speed: 1.0 / p.reverse_speed,
            kinematic_rate: 1.0 / KINEMATIC_TAU,
        }
    }

    /// Whether a state may reverse: a brake command from (near) standstill up to reverse's own
    /// top speed backwards drives backwards (a negative threshold: never).
    #[inline(always)]
    fn may_reverse(&self, s: &ModelState) -> bool {
        let p = &self.p;
        (s.vx < p.reverse_below) & (s.vx > -p.reverse_speed) & (p.reverse_below >= 0.0)
    }

    /// The weight of the dynamic model against the kinematic bicycle's: 1 above walking pace,
    /// judged by a bound on the fastest wheel's speed over the ground, so that a car sliding
    /// sideways or spinning on the spot is not taken for one at rest.
    #[inline(always)]
    fn dynamic_weight(&self, s: &ModelState) -> f32 {
        let p = &self.p;
        let wheel_speed = s.vx.abs() + s.vy.abs() + p.lf.max(p.lr) * s.yaw_rate.abs();
        ((wheel_speed - KINEMATIC_SPEED) * INV_BLEND_SPAN).clamp(0.0, 1.0)
    }

    /// Whether a state is in the regime where the reverse and walking-pace terms contribute
    /// nothing, so that `derivatives::<false>` gives the bits of `derivatives::<true>`: every
    /// rollout at speed, which is nearly every step of every iteration.
    #[inline(always)]
    fn at_speed(&self, s: &ModelState) -> bool {
        !self.may_reverse(s) & (self.dynamic_weight(s) == 1.0)
    }

    /// The accelerations (v_x, v_y, yaw rate) at `s` under `u`. `LOW_SPEED_TERMS = false` leaves
    /// out reverse and the kinematic blend, and is only called where [`Self::at_speed`] holds:
    /// there reverse's select is x - 0, which is x, and the blend selects the dynamic model's
    /// value itself.
    #[inline(always)]
    fn derivatives<const LOW_SPEED_TERMS: bool>(
        &self,
        s: &ModelState,
        u: ModelControl,
        inv: Reciprocals,
    ) -> [f32; 4] {
        let p = &self.p;
        let delta = s.steer * p.max_steer;
        let inv_vx = 1.0 / s.vx.abs().max(LOW_SPEED);
        // Longitudinal forces: drive at the rear, brakes on both axles (against the motion). A
        // brake command from (near) standstill is reverse drive instead, as in the car.
        let thr = u.throttle;
        let pedal = (-thr).max(0.0);
        let forward =
            p.drive_force * thr.max(0.0) * (1.0 - s.vx * inv.no_load_speed).clamp(0.0, 1.0);
        let backward = p.drive_force
            * p.reverse_share
            * pedal
            * (1.0 + s.vx * inv.reverse_speed).clamp(0.0, 1.0);
        // Selects, not branches: the lanes vectorise.
        // From (near) standstill to reverse's own top speed backwards; a car sliding backwards
        // faster brakes, and a negative threshold means no reverse.
        let below = LOW_SPEED_TERMS && self.may_reverse(s);
        let drive = forward - if below { backward } else { 0.0 };
        let brake_cmd = if below { 0.0 } else { pedal };
        let brake = p.brake_force * brake_cmd * (s.vx / 0.5).clamp(-1.0, 1.0);
        let fx_f = -brake * p.brake_front_share;
        let fx_r = drive - brake * (1.0 - p.brake_front_share);
        // Loads with longitudinal transfer from the previous acceleration estimate (drive).
        let fz_f = (p.mass * G * p.lr - (fx_f + fx_r) * p.cg_height) * inv.wheelbase;
        let fz_r = p.mass * G - fz_f;
        // Rolling backwards the steered wheel's slip angle has the steering angle the other way.
        let steer_sign = if s.vx < 0.0 { -1.0 } else { 1.0 };
        let alpha_f = fastmath::atan((s.vy + p.lf * s.yaw_rate) * inv_vx) - delta * steer_sign;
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
        if !LOW_SPEED_TERMS {
            return [ax, ay, yaw_acc, 0.0];
        }
        // At walking pace the kinematic bicycle: no side forces, the yaw rate and the lateral
        // velocity of the centre of mass those of rolling without slip. Above LOW_SPEED the
        // dynamic model's values are selected as they are (a blend with weights 1 and 0 could
        // still turn a -0 into +0), the same bits as the dynamic model alone.
        let dynamic = self.dynamic_weight(s);
        let kinematic = 1.0 - dynamic;
        let yaw_rate_kin = s.vx * sd / cd * inv.wheelbase;
        let inv_tau = inv.kinematic_rate;
        let ax_kin = (fx_r + fx_f * cd - drag) * inv.mass;
        let ay_kin = (p.lr * yaw_rate_kin - s.vy) * inv_tau;
        let yaw_acc_kin = (yaw_rate_kin - s.yaw_rate) * inv_tau;
        let blend = |d: f32, k: f32| {
            if dynamic == 1.0 {
                d
            } else {
                dynamic * d + kinematic * k
            }
        };
        [
            blend(ax, ax_kin),
            blend(ay, ay_kin),
            blend(yaw_acc, yaw_acc_kin),
            0.0,
        ]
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

    /// [`Self::substep`] for every lane, lanes innermost (the loop that vectorises).
    #[inline(always)]
    fn substep_lanes<const LOW_SPEED_TERMS: bool>(
        &self,
        states: &mut LaneState,
        u: &LaneControl,
        h: f32,
        inv: Reciprocals,
    ) {
        // The parameters copied to a local and the lanes written to fresh ones: the loop then
        // reads nothing its stores could alias, which is what lets the compiler vectorise it in
        // every build (without the copies, a build without incremental compilation kept this
        // loop scalar, and MPPI three times slower).
        let model = SingleTrack { p: self.p.clone() };
        let mut next = LaneState::default();
        for i in 0..LANES {
            let mut s = states.get(i);
            model.substep::<LOW_SPEED_TERMS>(&mut s, u.get(i), h, inv);
            next.set(i, s);
        }
        *states = next;
    }

    /// One explicit Euler substep of `h` seconds (`LOW_SPEED_TERMS` as in `derivatives`).
    #[inline(always)]
    fn substep<const LOW_SPEED_TERMS: bool>(
        &self,
        s: &mut ModelState,
        u: ModelControl,
        h: f32,
        inv: Reciprocals,
    ) {
        let max_step = self.p.steer_rate * h;
        s.steer += (u.steering - s.steer).clamp(-max_step, max_step);
        let [ax, ay, yaw_acc, _] = self.derivatives::<LOW_SPEED_TERMS>(s, u, inv);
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
        let inv = self.reciprocals();
        if self.takes_one_step(s, self.one_step_speed(dt)) {
            // `at_speed` holds: the form without the low-speed terms, which reads no
            // kinematic rate.
            self.substep::<false>(s, u, dt, inv);
            return;
        }
        let (n, h, inv) = self.substeps_of(dt, inv);
        for _ in 0..n {
            // The servo step does not change what `at_speed` reads.
            if self.at_speed(s) {
                self.substep::<false>(s, u, h, inv);
            } else {
                self.substep::<true>(s, u, h, inv);
            }
        }
    }

    #[inline(always)]
    fn step_lanes(&self, states: &mut LaneState, u: &LaneControl, dt: f32) {
        let inv = self.reciprocals();
        let v1 = self.one_step_speed(dt);
        // One choice for all lanes where they agree (a per-lane branch would keep them scalar).
        let (mut all_one, mut any_one) = (true, false);
        let mut one = [false; LANES];
        for (i, o) in one.iter_mut().enumerate() {
            *o = self.takes_one_step(&states.get(i), v1);
            all_one &= *o;
            any_one |= *o;
        }
        if all_one {
            self.substep_lanes::<false>(states, u, dt, inv);
            return;
        }
        // Some lanes need the substeps: all take them, and the lanes that take one step
        // (rare: a group with rollouts both fast and slow) get that step's result, each lane
        // the bits of `step`. An `if`, not `bool::then`: see `crate::simd::Kernel` on closures.
        let single = if any_one {
            let mut s = *states;
            self.substep_lanes::<false>(&mut s, u, dt, inv);
            Some(s)
        } else {
            None
        };
        let (n, h, inv) = self.substeps_of(dt, inv);
        // Substeps outside, lanes inside: the innermost loop is the one that vectorises.
        for _ in 0..n {
            // The form without the low-speed terms when every lane is at speed.
            let mut at_speed = true;
            for i in 0..LANES {
                at_speed &= self.at_speed(&states.get(i));
            }
            if at_speed {
                self.substep_lanes::<false>(states, u, h, inv);
            } else {
                self.substep_lanes::<true>(states, u, h, inv);
            }
        }
        if let Some(single) = single {
            for (i, &o) in one.iter().enumerate() {
                if o {
                    states.set(i, single.get(i));
                }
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

    fn drive(
        m: &SingleTrack,
        mut s: ModelState,
        steering: f32,
        throttle: f32,
        steps: usize,
    ) -> ModelState {
        for _ in 0..steps {
            m.step(&mut s, ModelControl { steering, throttle }, 0.02);
        }
        s
    }

    #[test]
    fn at_a_standstill_steering_alone_neither_turns_nor_brakes_the_car() {
        let m = SingleTrack::new(SingleTrackParams::nominal());
        let s = drive(&m, ModelState::default(), 1.0, 0.0, 50);
        assert!(s.yaw.abs() < 1e-6 && s.vx.abs() < 1e-6, "{s:?}");
        // Rolling at walking pace at full lock turns at the kinematic radius, wheelbase /
        // tan(max steer).
        let rolling = ModelState {
            vx: 0.25,
            steer: 1.0,
            ..Default::default()
        };
        let s = drive(&m, rolling, 1.0, 0.0, 25);
        let radius = s.vx / s.yaw_rate;
        let kinematic = (m.p.lf + m.p.lr) / m.p.max_steer.tan();
        assert!(s.vx > 0.2 && s.vx < 0.3, "still at walking pace: {s:?}");
        assert!(
            (radius / kinematic - 1.0).abs() < 0.05,
            "radius {radius} vs {kinematic}"
        );
    }

    #[test]
    fn at_speed_the_form_without_low_speed_terms_gives_the_same_bits() {
        // States round the regime's edges (walking pace by each of the three speeds, reverse's
        // threshold, sliding backwards) and well inside it, under every kind of command.
        let m = SingleTrack::new(SingleTrackParams::nominal());
        let inv = m.reciprocals();
        let speeds = [
            -6.0, -4.0, -1.49, -0.2, 0.0, 0.29, 0.31, 1.0, 1.4999, 1.5, 1.5001, 3.0, 12.0,
        ];
        let (mut fast, mut slow) = (0, 0);
        for &vx in &speeds {
            for &vy in &[-2.0, -0.7, 0.0, 0.3, 1.6] {
                for &yaw_rate in &[-4.0, -0.5, 0.0, 2.0, 5.0] {
                    for &steer in &[-1.0, -0.2, 0.0, 0.6] {
                        for &throttle in &[-1.0, -0.3, 0.0, 0.5, 1.0] {
                            let s = ModelState {
                                vx,
                                vy,
                                yaw_rate,
                                steer,
                                roll: 0.0,
                                ..Default::default()
                            };
                            let u = ModelControl {
                                steering: -steer,
                                throttle,
                            };
                            let full = m.derivatives::<true>(&s, u, inv).map(f32::to_bits);
                            if m.at_speed(&s) {
                                fast += 1;
                                let short = m.derivatives::<false>(&s, u, inv).map(f32::to_bits);
                                assert_eq!(short, full, "{s:?} {u:?}");
                            } else {
                                slow += 1;
                            }
                        }
                    }
                }
            }
        }
        // Both regimes are covered.
        assert!(fast > 1000 && slow > 1000, "{fast} at speed, {slow} not");
    }

    #[test]
    fn a_brake_command_from_rest_reverses_and_the_steering_turns_the_other_way() {
        let m = SingleTrack::new(SingleTrackParams::nominal());
        let s = drive(&m, ModelState::default(), 1.0, -1.0, 50);
        assert!(s.vx < -0.5 && s.vx > -m.p.reverse_speed, "reversing: {s:?}");
        assert!(
            s.yaw < -0.05,
            "left lock backwards turns the nose right: {s:?}"
        );
        // Rolling forward, the same command brakes.
        let rolling = ModelState {
            vx: 5.0,
            ..Default::default()
        };
        let mut p = SingleTrackParams::nominal();
        p.reverse_below = -1.0;
        let no_reverse = SingleTrack::new(p);
        let braked = drive(&m, rolling, 0.0, -1.0, 10);
        assert!(braked.vx > 0.5 && braked.vx < 4.5, "{braked:?}");
        assert_eq!(
            braked,
            drive(&no_reverse, rolling, 0.0, -1.0, 10),
            "braking, not reversing"
        );
        // Sliding backwards faster than reverse's top speed, it brakes too.
        let sliding = ModelState {
            vx: -6.0,
            ..Default::default()
        };
        let braked = drive(&m, sliding, 0.0, -1.0, 5);
        assert!(braked.vx > -6.0, "{braked:?}");
        assert_eq!(braked, drive(&no_reverse, sliding, 0.0, -1.0, 5));
        // Without reverse the car stays put.
        let s = drive(&no_reverse, ModelState::default(), 0.0, -1.0, 50);
        assert!(s.vx.abs() < 1e-3, "{s:?}");
    }

    /// A turn-in at speed: 6 m/s, a step of steering, then a sweep back.
    fn turn_in(m: &SingleTrack, dt: f32, seconds: f32) -> ModelState {
        let mut s = ModelState {
            vx: 6.0,
            ..Default::default()
        };
        let steps = (seconds / dt).round() as usize;
        for k in 0..steps {
            let t = k as f32 * dt;
            let u = ModelControl {
                steering: if t < 0.5 { 0.6 } else { 0.6 - (t - 0.5) },
                throttle: 0.3,
            };
            m.step(&mut s, u, dt);
        }
        s
    }

    #[test]
    fn the_car_steps_once_from_a_few_metres_a_second() {
        let m = SingleTrack::new(SingleTrackParams::nominal());
        let v1 = m.one_step_speed(0.02);
        // Above walking pace, below the 6 m/s the shipped scenarios drive at.
        assert!(v1 > LOW_SPEED && v1 < 5.0, "{v1}");
        // Stiffer tyres need more speed for one step; a shorter step less.
        let stiff = SingleTrack::new(SingleTrackParams {
            tire_b: 2.0 * m.p.tire_b,
            ..m.p.clone()
        });
        assert!(stiff.one_step_speed(0.02) > 1.9 * v1);
        assert!((m.one_step_speed(0.01) - 0.5 * v1).abs() < 1e-5);
    }

    /// The nominal model with one substep: a single Euler step at every speed.
    fn single_step_model() -> SingleTrack {
        SingleTrack::new(SingleTrackParams {
            substeps: 1,
            ..SingleTrackParams::nominal()
        })
    }

    #[test]
    fn a_step_is_one_euler_step_above_the_one_step_speed_and_its_substeps_below() {
        let m = SingleTrack::new(SingleTrackParams::nominal());
        let single = single_step_model();
        let v1 = m.one_step_speed(0.02);
        let u = ModelControl {
            steering: 0.5,
            throttle: 0.4,
        };
        let at = |vx: f32| ModelState {
            vx,
            vy: 0.2,
            yaw_rate: 0.5,
            steer: 0.3,
            ..Default::default()
        };
        // Between the half step's threshold and the whole step's: each half step is one Euler
        // step of 0.01 s, and the whole step two substeps of 0.01 s.
        for vx in [0.55 * v1, 0.75 * v1, 0.95 * v1] {
            let (mut whole, mut halves) = (at(vx), at(vx));
            m.step(&mut whole, u, 0.02);
            m.step(&mut halves, u, 0.01);
            m.step(&mut halves, u, 0.01);
            assert_eq!(format!("{whole:?}"), format!("{halves:?}"), "vx {vx}");
        }
        // At and above the threshold: one Euler step of 0.02 s, which two halves are not.
        for vx in [v1, 1.2 * v1, 2.0 * v1] {
            let (mut whole, mut one, mut halves) = (at(vx), at(vx), at(vx));
            m.step(&mut whole, u, 0.02);
            single.step(&mut one, u, 0.02);
            m.step(&mut halves, u, 0.01);
            m.step(&mut halves, u, 0.01);
            assert_eq!(format!("{whole:?}"), format!("{one:?}"), "vx {vx}");
            assert_ne!(format!("{whole:?}"), format!("{halves:?}"), "vx {vx}");
        }
    }

    #[test]
    fn one_step_at_speed_drives_as_the_substepped_model_does() {
        let m = SingleTrack::new(SingleTrackParams::nominal());
        // Steps of 0.0025 s, one Euler step each from an eighth of the threshold: the
        // reference. Steps of 0.01 s are one Euler step each from half the threshold: the
        // substepped model (two substeps of 0.01 s) wherever this manoeuvre goes.
        let reference = turn_in(&m, 0.0025, 1.5);
        let substepped = turn_in(&m, 0.01, 1.5);
        let one_step = turn_in(&m, 0.02, 1.5);
        let apart =
            |a: &ModelState| ((a.x - reference.x).powi(2) + (a.y - reference.y).powi(2)).sqrt();
        // Explicit Euler's error is first order in the step: twice the step, about twice the
        // error (0.07 m and 0.16 m after 12 m here), far below what the model's identification
        // leaves (vehicles/README.md).
        assert!(apart(&substepped) < 0.1, "{}", apart(&substepped));
        // The 0.02 s steps are single steps, not the substeps again.
        assert!(
            apart(&one_step) > 1.5 * apart(&substepped),
            "{}",
            apart(&one_step)
        );
        assert!(
            apart(&one_step) < 3.0 * apart(&substepped),
            "{}",
            apart(&one_step)
        );
        assert!((one_step.yaw - reference.yaw).abs() < 0.05);
    }

    #[test]
    fn at_the_one_step_speed_a_yaw_disturbance_decays_without_ringing() {
        let m = SingleTrack::new(SingleTrackParams::nominal());
        let single = single_step_model();
        let dt = 0.02;
        let v1 = m.one_step_speed(dt);
        // The yaw rate after each of 10 steps from 1 rad/s, no steering.
        let rates = |model: &SingleTrack, vx: f32| -> Vec<f32> {
            let mut s = ModelState {
                vx,
                yaw_rate: 1.0,
                ..Default::default()
            };
            let u = ModelControl {
                steering: 0.0,
                throttle: 0.1,
            };
            (0..10)
                .map(|_| {
                    model.step(&mut s, u, dt);
                    s.yaw_rate
                })
                .collect()
        };
        // One step at and above the threshold, substeps below it: the disturbance decays and
        // overshoots by under 1% (the side slip's coupling), as the continuous model does.
        for vx in [1.01 * v1, 2.0 * v1, 0.5 * v1] {
            let r = rates(&m, vx);
            assert!(r.iter().all(|&r| r > -0.01), "{vx} m/s: {r:?}");
            assert!(r[9].abs() < 0.01, "{vx} m/s: {r:?}");
        }
        // Just above the threshold the model's steps are the single-step model's.
        assert_eq!(rates(&m, 1.01 * v1), rates(&single, 1.01 * v1));
        // One step below the threshold rings: the sign flips every step.
        let r = rates(&single, 0.5 * v1);
        let flips = r.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
        assert!(flips >= 8, "{r:?}");
    }
}
