use msgs::{derive_seed, SplitMix64, VehicleState};
use sim::TrueState;

/// The `ground_truth` estimator: the simulator's true state with optional white noise (the
/// GPS-based baseline of the paper).
#[derive(Debug, Clone)]
pub struct GroundTruthEstimator {
    position_noise: f64,
    heading_noise: f64,
    velocity_noise: f64,
    rng: SplitMix64,
}

impl GroundTruthEstimator {
    /// An estimator with these noise levels; its stream derives from the run's seed.
    pub fn new(seed: u64, position_noise: f64, heading_noise: f64, velocity_noise: f64) -> Self {
        GroundTruthEstimator {
            position_noise,
            heading_noise,
            velocity_noise,
            rng: SplitMix64::new(derive_seed(seed, "estimator.ground_truth")),
        }
    }

    /// The estimate for this true state.
    pub fn estimate(&mut self, truth: &TrueState) -> VehicleState {
        let mut s = truth.state;
        if self.position_noise > 0.0 {
            s.pose.x += self.position_noise * self.rng.next_normal();
            s.pose.y += self.position_noise * self.rng.next_normal();
        }
        if self.heading_noise > 0.0 {
            s.pose.yaw += self.heading_noise * self.rng.next_normal();
        }
        if self.velocity_noise > 0.0 {
            s.vx += self.velocity_noise * self.rng.next_normal();
            s.vy += self.velocity_noise * self.rng.next_normal();
        }
        s
    }
}

/// The particle-filter estimator: the filter fed with the sensors' samples (its maps come from
/// the vision stage).
pub struct FilterEstimator {
    /// The filter.
    pub filter: stack::pf::ParticleFilter,
    /// Time of the previous IMU sample.
    pub last_imu: Option<msgs::SimTime>,
}

impl FilterEstimator {
    /// Propagates the filter with an IMU sample.
    pub fn on_imu(&mut self, imu: &msgs::ImuSample) {
        let dt = self
            .last_imu
            .map(|t| (imu.stamp.0 - t.0) as f32 * 1e-9)
            .unwrap_or(0.0);
        self.last_imu = Some(imu.stamp);
        if dt > 0.0 {
            self.filter.propagate(imu, dt);
        }
    }

    /// A wheel-speed update, once per sample as it arrives from a sensor at `rate_hz` (a
    /// dropped sample never reaches the filter), with what the actuators did meanwhile.
    pub fn on_wheels(
        &mut self,
        wheels: &msgs::WheelSpeeds,
        rate_hz: f32,
        ctx: &stack::pf::WheelContext,
    ) {
        self.filter.update_wheels_in(wheels, rate_hz, ctx);
    }

    /// The estimate as the controller's state at the time of `truth` (its stamp, and steering
    /// from the servo's feedback; roll unknown).
    pub fn estimate_at(&self, truth: &super::EstimateTruth) -> VehicleState {
        let e = self.filter.estimate();
        VehicleState {
            stamp: truth.stamp,
            pose: msgs::Pose2 {
                x: e.x,
                y: e.y,
                yaw: e.yaw,
            },
            vx: e.vx,
            vy: e.vy,
            yaw_rate: e.yaw_rate,
            roll: 0.0,
            steering: truth.steering,
        }
    }
}
