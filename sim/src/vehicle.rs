use crate::motor::Motor;
use crate::tire::combined_slip_force;
use crate::world::TAG_CHASSIS;
use crate::VehicleParams;
use msgs::Control;
use rapier3d::prelude::*;

/// Air density, kg/m^3.
const AIR_DENSITY: f32 = 1.2;

/// Wheel order everywhere: front-left, front-right, rear-left, rear-right.
pub(crate) const WHEELS: usize = 4;

/// What one wheel did in the last step (for sensors and diagnostics).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct WheelContact {
    /// Normal load, N (0 in the air).
    pub load: f32,
    /// Slip angle of the tyre, rad.
    pub slip_angle: f32,
}

/// The car: a chassis rigid body with four ray-cast wheels, a spring-damper each, a combined-slip
/// tyre model and a spin state per wheel.
pub(crate) struct Vehicle {
    pub params: VehicleParams,
    pub body: RigidBodyHandle,
    pub collider: ColliderHandle,
    motor: Motor,
    /// Wheel spin, rad/s.
    pub omega: [f32; WHEELS],
    /// Steering angle at the wheels, rad.
    pub steer: f32,
    last_compression: [f32; WHEELS],
    pub contacts: [WheelContact; WHEELS],
    hardpoints: [Vector; WHEELS],
    rest_length: f32,
    substeps: usize,
}

impl Vehicle {
    /// Places a car at `pose` (x, y, yaw) with its wheels on the ground at height `ground_z`.
    pub fn spawn(
        physics: &mut PhysicsWorld,
        params: VehicleParams,
        pose: [f64; 3],
        ground_z: f64,
        substeps: usize,
    ) -> Self {
        let c = &params.chassis;
        let r = params.tire.radius as f32;
        // The suspension hardpoints sit at the height of the centre of mass; the ray from each
        // reaches the ground through the spring's rest length plus the wheel radius.
        let static_length = c.cg_height as f32 - r;
        let rest_length = static_length + params.suspension.static_compression as f32;
        let (lf, lr) = (c.cg_to_front as f32, (c.wheelbase - c.cg_to_front) as f32);
        let hw = (c.track_width / 2.0) as f32;
        let hardpoints = [
            Vector::new(lf, hw, 0.0),
            Vector::new(lf, -hw, 0.0),
            Vector::new(-lr, hw, 0.0),
            Vector::new(-lr, -hw, 0.0),
        ];
        let inertia = Vector::new(
            c.inertia[0] as f32,
            c.inertia[1] as f32,
            c.inertia[2] as f32,
        );
        let body = RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(
                Vector::new(
                    pose[0] as f32,
                    pose[1] as f32,
                    (ground_z + c.cg_height) as f32,
                ),
                Rotation::from_rotation_z(pose[2] as f32),
            ))
            .additional_mass_properties(MassProperties::new(Vector::ZERO, c.mass as f32, inertia))
            .can_sleep(false)
            .build();
        let body = physics.insert_body(body);
        let he = c.half_extents;
        // The box starts above the wheels' lowest point so that it touches the ground only when
        // the car rolls over or bottoms out hard.
        let box_bottom = 0.05 - c.cg_height;
        let collider = ColliderBuilder::cuboid(he[0] as f32, he[1] as f32, he[2] as f32)
            .translation(Vector::new(0.0, 0.0, (box_bottom + he[2]) as f32))
            .density(0.0)
            .friction(0.5)
            .active_events(ActiveEvents::COLLISION_EVENTS)
            .user_data(TAG_CHASSIS);
        let collider = physics.insert_collider(collider, Some(body));
        let motor = Motor::new(params.motor.clone());
        Vehicle {
            params,
            body,
            collider,
            motor,
            omega: [0.0; WHEELS],
            steer: 0.0,
            last_compression: [params_static_compression(rest_length, static_length); WHEELS],
            contacts: [WheelContact::default(); WHEELS],
            hardpoints,
            rest_length,
            substeps,
        }
    }

    /// Computes and applies suspension, tyre and drag forces for one physics step of `dt`
    /// seconds, and advances the wheel-spin states. `mu_at(x, y)` is the surface friction.
    pub fn apply_forces(
        &mut self,
        physics: &mut PhysicsWorld,
        control: Control,
        dt: f32,
        mu_at: impl Fn(f32, f32) -> f32,
    ) {
        let p = &self.params;
        let control = control.clamped();
        // Steering servo: rate-limited towards the commanded angle.
        let max_angle = (p.steering.max_angle_deg as f32).to_radians();
        let target = control.steering as f32 * max_angle;
        let max_step = (p.steering.max_rate_deg_s as f32).to_radians() * dt;
        self.steer += (target - self.steer).clamp(-max_step, max_step);

        let body = &physics.bodies[self.body];
        let pose = *body.position();
        let up = pose.rotation * Vector::Z;
        let body_fwd = pose.rotation * Vector::X;
        let ray_len = self.rest_length + p.tire.radius as f32;
        let filter = QueryFilter::default().exclude_rigid_body(self.body);

        let r = p.tire.radius as f32;
        let rear_speed = 0.5 * (self.omega[2] + self.omega[3]) * r;
        // Reverse engages by the car's motion over the ground, not the wheels': a wheel locked
        // under braking at speed reads zero.
        let forward_speed = body.linvel().dot(body_fwd);
        let (drive_cmd, brake_cmd) = self.motor.split(control.throttle as f32, forward_speed);
        let drive =
            self.motor
                .drive_torque(drive_cmd, rear_speed, 0.5 * (self.omega[2] + self.omega[3]));

        let mut forces: [(Vector, Vector); WHEELS] = [(Vector::ZERO, Vector::ZERO); WHEELS];
        // NOTE: indexed by wheel: omega, contacts, hardpoints and forces are parallel arrays.
        #[allow(clippy::needless_range_loop)]
        for w in 0..WHEELS {
            let origin = pose.transform_point(self.hardpoints[w]);
            let ray = Ray::new(origin, -up);
            let hit = physics.cast_ray_and_get_normal(&ray, ray_len, true, filter);
            let front = w < 2;
            let inertia = if front {
                p.tire.front_inertia
            } else {
                p.tire.rear_inertia
            } as f32;
            let drive_torque = if front { 0.0 } else { drive };
            let brake_torque = self.motor.brake_torque(brake_cmd, front);
            let Some((_, hit)) = hit else {
                // In the air: the wheel spins up or down under drive and brake alone.
                self.omega[w] =
                    integrate_spin(self.omega[w], drive_torque, brake_torque, inertia, dt);
                self.last_compression[w] = 0.0;
                self.contacts[w] = WheelContact::default();
                continue;
            };
            let toi = hit.time_of_impact;
            let normal = hit.normal;
            let compression = (ray_len - toi).max(0.0);
            let rate = (compression - self.last_compression[w]) / dt;
            self.last_compression[w] = compression;
            let s = &p.suspension;
            let bump = (compression - s.travel as f32).max(0.0) * s.stiffness as f32 * 20.0;
            let load = (s.stiffness as f32 * compression + s.damping as f32 * rate + bump).max(0.0);
            let contact = origin - up * toi;

            // Wheel axes in the ground plane.
            let heading = if front {
                Rotation::from_axis_angle(up, self.steer) * body_fwd
            } else {
                body_fwd
            };
            let long = (heading - normal * normal.dot(heading)).normalize_or_zero();
            let lat = normal.cross(long);
            let v = physics.bodies[self.body].velocity_at_point(contact);
            let (v_long, v_lat) = (v.dot(long), v.dot(lat));
            let mu = mu_at(contact.x, contact.y);

            // Substeps: the wheel's spin is far stiffer than the chassis, so it is integrated
            // with the chassis velocity held, and the mean tyre force is applied.
            let sub_dt = dt / self.substeps as f32;
            let rolling = p.tire.rolling_resistance as f32 * load * r;
            let (mut fx_sum, mut fy_sum) = (0.0, 0.0);
            let mut omega = self.omega[w];
            for _ in 0..self.substeps {
                let f = combined_slip_force(&p.tire, v_long, v_lat, omega * r, load, mu);
                fx_sum += f.longitudinal;
                fy_sum += f.lateral;
                let torque = drive_torque - f.longitudinal * r;
                omega = integrate_spin(omega, torque, brake_torque + rolling, inertia, sub_dt);
            }
            self.omega[w] = omega;
            let n = self.substeps as f32;
            let (fx, fy) = (fx_sum / n, fy_sum / n);
            self.contacts[w] = WheelContact {
                load,
                slip_angle: v_lat.atan2(v_long.abs().max(0.1)),
            };
            forces[w] = (normal * load + long * fx + lat * fy, contact);
        }

        let body = &mut physics.bodies[self.body];
        body.reset_forces(true);
        body.reset_torques(true);
        for (force, point) in forces {
            if force != Vector::ZERO {
                body.add_force_at_point(force, point, true);
            }
        }
        let v = body.linvel();
        let drag = -0.5 * AIR_DENSITY * p.chassis.drag_area as f32 * v.length() * v;
        body.add_force(drag, true);
    }
}

fn params_static_compression(rest: f32, static_len: f32) -> f32 {
    rest - static_len
}

/// One explicit step of a wheel's spin: `torque` accelerates it, `resisting` (brake, rolling
/// resistance; a magnitude) decelerates it towards zero but never reverses it.
#[inline]
fn integrate_spin(omega: f32, torque: f32, resisting: f32, inertia: f32, dt: f32) -> f32 {
    let free = omega + torque / inertia * dt;
    let stop = resisting / inertia * dt;
    if free.abs() <= stop {
        0.0
    } else {
        free - stop * free.signum()
    }
}
