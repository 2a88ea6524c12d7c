//! The steady-state cornering test (the constant-radius method of SAE J266): drive a circle with
//! a speed target that rises past what the car can hold, and record the largest lateral
//! acceleration it held on the circle. Run on the simulated car and on a planning model, it tells
//! how far the model's grip limit is from the car's, which the fit's short-horizon prediction
//! error alone does not show.

use crate::{Dynamics, ModelControl, ModelState, SingleTrack, SingleTrackParams};

/// Radius of the test circle, m (tight enough to reach the limit at moderate speed).
pub const TEST_RADIUS_M: f32 = 10.0;
/// Distance from the circle within which the car still counts as holding it, m.
pub const HOLD_M: f32 = 1.0;
/// Distance from the circle at which the test ends, m.
pub const GIVE_UP_M: f32 = 5.0;
/// Speed target at the start of the test, m/s.
pub const START_SPEED_MPS: f32 = 3.0;
/// Rise of the speed target, m/s per second.
pub const SPEED_RAMP_MPS2: f32 = 0.1;
/// Length of the test, s (the target reaches 15 m/s).
pub const TEST_SECONDS: f32 = 120.0;
/// Span over which the lateral acceleration must be held, in steps of [`TEST_DT`] (1 s): the
/// result is the best mean over this span, so a spike as the car lets go does not count.
pub const HOLD_STEPS: usize = 50;
/// Step of the test, s.
pub const TEST_DT: f32 = 0.02;
const G: f32 = 9.81;

/// The command of the test at time `t` (s) for a car at (`x`, `y`, `yaw`) with forward speed
/// `vx`: pure pursuit on a counter-clockwise circle of `radius` about the origin, and a speed
/// loop on a target rising [`SPEED_RAMP_MPS2`] from [`START_SPEED_MPS`]. `wheelbase` (m) and `max_steer` (the
/// steering angle at a command of 1, rad) are the car's.
fn ramp_command(
    t: f32,
    pose: [f32; 3],
    vx: f32,
    radius: f32,
    wheelbase: f32,
    max_steer: f32,
) -> ModelControl {
    let [x, y, yaw] = pose;
    let target = START_SPEED_MPS + SPEED_RAMP_MPS2 * t;
    // Aim at the point on the circle 2 m (plus 0.2 s of travel) ahead of the car's own angle.
    let ang = y.atan2(x) + (2.0 + vx.max(0.0) * 0.2) / radius;
    let (dx, dy) = (radius * ang.cos() - x, radius * ang.sin() - y);
    let local_y = -yaw.sin() * dx + yaw.cos() * dy;
    let curvature = 2.0 * local_y / (dx * dx + dy * dy).max(1.0);
    ModelControl {
        steering: ((curvature * wheelbase).atan() / max_steer).clamp(-1.0, 1.0),
        throttle: (0.3 * (target - vx) + 0.15).clamp(-0.6, 0.65),
    }
}

/// Tracks the test: the best mean lateral acceleration (g) over [`HOLD_STEPS`] consecutive
/// samples all within [`HOLD_M`] of the circle, and whether the car has left it for good.
#[derive(Debug, Clone, Default)]
struct LimitTracker {
    recent: std::collections::VecDeque<f32>,
    best_g: f32,
    gone: bool,
}

impl LimitTracker {
    /// Feeds one sample: the distance of the car from the circle's centre, its forward speed and
    /// yaw rate. Returns false once the car has left the circle (the test is over).
    fn update(&mut self, distance_from_centre: f32, radius: f32, vx: f32, yaw_rate: f32) -> bool {
        let off = (radius - distance_from_centre).abs();
        // A non-finite distance or speed (a model that diverged) also ends the test.
        if off.is_nan() || off >= GIVE_UP_M || !vx.is_finite() {
            self.gone = true;
        } else if off < HOLD_M {
            self.recent.push_back(vx * yaw_rate / G);
            if self.recent.len() > HOLD_STEPS {
                self.recent.pop_front();
            }
            if self.recent.len() == HOLD_STEPS {
                let mean = self.recent.iter().sum::<f32>() / HOLD_STEPS as f32;
                self.best_g = self.best_g.max(mean);
            }
        } else {
            // Off the circle: the span must start again.
            self.recent.clear();
        }
        !self.gone
    }

    /// The best lateral acceleration held over [`HOLD_STEPS`], g.
    fn best_g(&self) -> f32 {
        self.best_g
    }
}

/// What the test reads from the car after each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestObservation {
    /// Map pose (x, y, yaw), m and rad; the circle is centred on the origin.
    pub pose: [f32; 3],
    /// Forward speed, m/s.
    pub vx: f32,
    /// Yaw rate, rad/s.
    pub yaw_rate: f32,
}

/// Drives the test on any car: `start` is where it stands (on the circle of `radius`, facing
/// counter-clockwise), `step` applies one command for [`TEST_DT`] and returns what follows.
/// The car and the planning model go through this same loop, so their results compare.
/// Returns the best lateral acceleration held, g.
pub fn run_cornering_test(
    radius: f32,
    wheelbase: f32,
    max_steer: f32,
    start: TestObservation,
    mut step: impl FnMut(ModelControl) -> TestObservation,
) -> f32 {
    let mut tracker = LimitTracker::default();
    let mut now = start;
    for k in 0..(TEST_SECONDS / TEST_DT) as usize {
        let [x, y, _] = now.pose;
        if !tracker.update(x.hypot(y), radius, now.vx, now.yaw_rate) {
            break;
        }
        let u = ramp_command(
            k as f32 * TEST_DT,
            now.pose,
            now.vx,
            radius,
            wheelbase,
            max_steer,
        );
        now = step(u);
    }
    tracker.best_g()
}

/// The planning model's result on the test: the largest lateral acceleration (g) it holds on a
/// circle of `radius`, starting at [`START_SPEED_MPS`].
pub fn model_cornering_limit(params: &SingleTrackParams, radius: f32) -> f32 {
    dynamics_cornering_limit(
        &SingleTrack::new(params.clone()),
        params.lf + params.lr,
        params.max_steer,
        radius,
    )
}

/// The same test on any planning model, driven with the car's `wheelbase` (m) and `max_steer`
/// (rad at a command of 1) in its steering law.
pub fn dynamics_cornering_limit<D: Dynamics>(
    model: &D,
    wheelbase: f32,
    max_steer: f32,
    radius: f32,
) -> f32 {
    let mut s = ModelState {
        x: radius,
        yaw: std::f32::consts::FRAC_PI_2,
        vx: START_SPEED_MPS,
        ..Default::default()
    };
    let observe = |s: &ModelState| TestObservation {
        pose: [s.x, s.y, s.yaw],
        vx: s.vx,
        yaw_rate: s.yaw_rate,
    };
    let start = observe(&s);
    run_cornering_test(radius, wheelbase, max_steer, start, |u| {
        model.step(&mut s, u, TEST_DT);
        observe(&s)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_model_limit_follows_its_friction_and_stays_below_it() {
        let at = |mu: f32| {
            let mut p = SingleTrackParams::nominal();
            p.mu = mu;
            model_cornering_limit(&p, TEST_RADIUS_M)
        };
        let (low, high) = (at(0.6), at(0.9));
        // A car cannot corner harder than its friction; part of it goes to the drive force.
        assert!(low > 0.45 && low < 0.6, "mu 0.6: {low} g");
        assert!(high > 0.7 && high < 0.9, "mu 0.9: {high} g");
        assert!(high > low * 1.3, "{low} -> {high}");
    }

    #[test]
    fn only_a_value_held_for_the_whole_span_counts_and_leaving_ends_the_test() {
        let mut t = LimitTracker::default();
        for _ in 0..HOLD_STEPS {
            assert!(t.update(10.2, 10.0, 8.0, 0.8));
        }
        // A spike shorter than the span, then a stretch off the line: neither counts alone.
        for _ in 0..5 {
            assert!(t.update(10.2, 10.0, 9.0, 1.5));
        }
        for _ in 0..HOLD_STEPS {
            assert!(
                t.update(11.5, 10.0, 9.0, 1.5),
                "1.5 m off: not held, not gone"
            );
        }
        assert!(!t.update(16.0, 10.0, 9.0, 0.5));
        assert!(!t.update(10.0, 10.0, 9.0, 0.5), "the test stays over");
        // The best 1 s mean: 45 samples at 6.4 m/s^2 and the 5 of the spike.
        let best = (45.0 * 6.4 + 5.0 * 13.5) / 50.0 / 9.81;
        assert!((t.best_g() - best).abs() < 1e-5, "{} vs {best}", t.best_g());
    }
}
