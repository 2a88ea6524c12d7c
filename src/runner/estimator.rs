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
