//! The paper's lesson A: the state handed to the controller is propagated forward with the IMU
//! to the time its command will take effect.

use msgs::{ImuSample, SimTime, VehicleState};
use std::collections::VecDeque;

/// Integrates an estimate forward in time with the IMU samples that arrived since it was valid,
/// holding the newest sample's rates for the stretch no sample covers yet (the future the
/// command will act in).
///
/// The kinematics are the filter's motion model without its noise: the pose moves with the
/// body-frame velocity, the heading with the gyro's yaw rate, and the body velocity with the
/// measured acceleration plus the rotating-frame term omega x v.
#[derive(Debug, Clone)]
pub struct ImuForward {
    /// Samples, oldest first; those older than any estimate still to come are dropped.
    samples: VecDeque<ImuSample>,
    /// Samples kept at most (a bound on memory when nothing is predicted for a while).
    capacity: usize,
}

impl ImuForward {
    /// A predictor that keeps the last `capacity` IMU samples (for example one second at 200 Hz:
    /// enough for any latency an estimate may have).
    pub fn new(capacity: usize) -> Self {
        ImuForward {
            samples: VecDeque::with_capacity(capacity.max(1)),
            capacity: capacity.max(1),
        }
    }

    /// Takes an IMU sample (samples arrive in time order).
    pub fn push(&mut self, sample: ImuSample) {
        if self.samples.len() == self.capacity {
            self.samples.pop_front();
        }
        self.samples.push_back(sample);
    }

    /// Forgets samples a prediction from `stamp` or later will never read (all but the newest
    /// one at or before `stamp`).
    pub fn forget_before(&mut self, stamp: SimTime) {
        while self.samples.len() > 1 && self.samples[1].stamp <= stamp {
            self.samples.pop_front();
        }
    }

    /// `state` (valid at its stamp) carried forward to `to`. Each sample's rates hold from its
    /// stamp to the next sample's; the stretch before the first sample uses the first, the
    /// stretch after the last the last. Without any sample, or with `to` not after the state's
    /// stamp, the state is returned unchanged.
    pub fn predict(&self, state: &VehicleState, to: SimTime) -> VehicleState {
        let mut s = *state;
        if to <= state.stamp || self.samples.is_empty() {
            return s;
        }
        let n = self.samples.len();
        // The sample in force at the state's stamp: the newest at or before it (or the first).
        let mut k = self
            .samples
            .iter()
            .rposition(|m| m.stamp <= state.stamp)
            .unwrap_or(0);
        let mut t = state.stamp;
        while t < to {
            let end = if k + 1 < n {
                self.samples[k + 1].stamp.min(to)
            } else {
                to
            };
            if end > t {
                step(&mut s, &self.samples[k], (end.0 - t.0) as f64 * 1e-9);
            }
            t = end;
            k += 1;
            if k >= n {
                k = n - 1;
            }
        }
        s.stamp = to;
        s
    }
}

/// One Euler step of `dt` seconds with the sample's acceleration and yaw rate.
fn step(s: &mut VehicleState, imu: &ImuSample, dt: f64) {
    let (ax, ay, wz) = (imu.accel[0], imu.accel[1], imu.gyro[2]);
    let (sin, cos) = s.pose.yaw.sin_cos();
    s.pose.x += (s.vx * cos - s.vy * sin) * dt;
    s.pose.y += (s.vx * sin + s.vy * cos) * dt;
    s.pose.yaw += wz * dt;
    let (ux, uy) = (s.vx, s.vy);
    s.vx = ux + (ax + wz * uy) * dt;
    s.vy = uy + (ay - wz * ux) * dt;
    s.yaw_rate = wz;
}

#[cfg(test)]
mod tests {
    use super::*;
    use msgs::Pose2;

    fn sample(ms: u64, ax: f64, wz: f64) -> ImuSample {
        ImuSample {
            stamp: SimTime(ms * 1_000_000),
            accel: [ax, 0.0, 9.81],
            gyro: [0.0, 0.0, wz],
        }
    }

    fn state(ms: u64, vx: f64) -> VehicleState {
        VehicleState {
            stamp: SimTime(ms * 1_000_000),
            pose: Pose2::default(),
            vx,
            ..Default::default()
        }
    }

    #[test]
    fn constant_speed_moves_the_pose_by_speed_times_time() {
        let mut f = ImuForward::new(200);
        for ms in (0..=20).step_by(5) {
            f.push(sample(ms, 0.0, 0.0));
        }
        let p = f.predict(&state(0, 5.0), SimTime(40_000_000));
        assert!((p.pose.x - 0.2).abs() < 1e-12, "{p:?}");
        assert_eq!(p.stamp, SimTime(40_000_000));
    }

    #[test]
    fn each_sample_holds_until_the_next() {
        let mut f = ImuForward::new(200);
        f.push(sample(0, 0.0, 0.0));
        f.push(sample(10, 2.0, 0.0));
        f.push(sample(20, 0.0, 0.5));
        // From 5 ms: 5 ms at rest, 10 ms at 2 m/s^2, then the yaw rate to 40 ms.
        let p = f.predict(&state(5, 1.0), SimTime(40_000_000));
        assert!((p.vx - (1.0 + 2.0 * 0.010)).abs() < 1e-12, "{p:?}");
        assert!((p.pose.yaw - 0.5 * 0.020).abs() < 1e-12, "{p:?}");
        assert_eq!(p.yaw_rate, 0.5);
    }

    #[test]
    fn no_samples_or_no_time_changes_nothing() {
        let f = ImuForward::new(10);
        let s = state(10, 3.0);
        assert_eq!(f.predict(&s, SimTime(50_000_000)), s);
        let mut g = ImuForward::new(10);
        g.push(sample(0, 1.0, 1.0));
        assert_eq!(g.predict(&s, s.stamp), s);
    }

    #[test]
    fn forgetting_keeps_the_sample_in_force() {
        let mut f = ImuForward::new(10);
        for ms in [0, 5, 10, 15] {
            f.push(sample(ms, ms as f64, 0.0));
        }
        f.forget_before(SimTime(12_000_000));
        // The 10 ms sample is still in force at 12 ms.
        let p = f.predict(&state(12, 0.0), SimTime(15_000_000));
        assert!((p.vx - 10.0 * 0.003).abs() < 1e-12, "{p:?}");
    }
}
