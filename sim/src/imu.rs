use crate::ImuParams;
use msgs::{ImuSample, SimTime};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// A MEMS-like IMU at the centre of mass.
///
/// The true specific force and angular rate are computed at every physics step and passed
/// through two cascaded first-order low-pass filters at the sensor's bandwidth (its
/// anti-aliasing filter), so that the one-step spikes of rigid contacts come out as the short,
/// bounded bumps a real sensor reports. A sample adds white noise and a bias that walks, and
/// saturates at the sensor's full-scale range.
#[derive(Debug, Clone)]
pub struct ImuModel {
    params: ImuParams,
    stage1: [f64; 6],
    stage2: [f64; 6],
    accel_bias: [f64; 3],
    gyro_bias: [f64; 3],
    primed: bool,
    last_sample_time: Option<SimTime>,
    rng: ChaCha8Rng,
}

impl ImuModel {
    /// An IMU with these error parameters; noise and bias walk draw from `rng`.
    pub fn new(params: ImuParams, rng: ChaCha8Rng) -> Self {
        let (accel_bias, gyro_bias) = (params.accel_bias, params.gyro_bias);
        ImuModel {
            params,
            stage1: [0.0; 6],
            stage2: [0.0; 6],
            accel_bias,
            gyro_bias,
            primed: false,
            last_sample_time: None,
            rng,
        }
    }

    /// Feeds the true body-frame specific force and angular rate over one physics step `dt`.
    pub fn feed(&mut self, accel: [f64; 3], gyro: [f64; 3], dt: f64) {
        let x = [accel[0], accel[1], accel[2], gyro[0], gyro[1], gyro[2]];
        if !self.primed {
            self.stage1 = x;
            self.stage2 = x;
            self.primed = true;
            return;
        }
        let a = 1.0 - (-std::f64::consts::TAU * self.params.bandwidth_hz * dt).exp();
        for (i, &xi) in x.iter().enumerate() {
            self.stage1[i] += a * (xi - self.stage1[i]);
            self.stage2[i] += a * (self.stage1[i] - self.stage2[i]);
        }
    }

    /// Takes a sample at `stamp`: the filtered signal plus bias and white noise.
    pub fn sample(&mut self, stamp: SimTime) -> ImuSample {
        let dt = self
            .last_sample_time
            .map(|t| (stamp.0 - t.0) as f64 / 1e9)
            .unwrap_or(0.0);
        self.last_sample_time = Some(stamp);
        let walk_a = self.params.accel_bias_walk * dt.sqrt();
        let walk_g = self.params.gyro_bias_walk * dt.sqrt();
        let mut accel = [0.0; 3];
        let mut gyro = [0.0; 3];
        for i in 0..3 {
            self.accel_bias[i] += walk_a * self.normal();
            self.gyro_bias[i] += walk_g * self.normal();
            let (ar, gr) = (self.params.accel_range, self.params.gyro_range);
            accel[i] =
                (self.stage2[i] + self.accel_bias[i] + self.params.accel_noise * self.normal())
                    .clamp(-ar, ar);
            gyro[i] =
                (self.stage2[3 + i] + self.gyro_bias[i] + self.params.gyro_noise * self.normal())
                    .clamp(-gr, gr);
        }
        ImuSample { stamp, accel, gyro }
    }

    fn normal(&mut self) -> f64 {
        self.rng.sample(StandardNormal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// An IMU without noise or bias, so that what comes out is the filter and the range alone.
    fn ideal() -> ImuModel {
        let params = ImuParams {
            accel_noise: 0.0,
            gyro_noise: 0.0,
            accel_bias: [0.0; 3],
            gyro_bias: [0.0; 3],
            accel_bias_walk: 0.0,
            gyro_bias_walk: 0.0,
            ..ImuParams::default()
        };
        ImuModel::new(params, ChaCha8Rng::seed_from_u64(1))
    }

    #[test]
    fn a_one_step_spike_comes_out_as_a_smaller_longer_bump() {
        // A one-step 100 m/s^2 spike at 400 Hz, inside the range: the anti-aliasing filter, not
        // the range, must shape it.
        let dt = 1.0 / 400.0;
        let mut imu = ideal();
        imu.feed([0.0; 3], [0.0; 3], dt);
        imu.feed([100.0, 0.0, 0.0], [0.0; 3], dt);
        let mut out = Vec::new();
        for k in 0..12u64 {
            out.push(imu.sample(SimTime(k * 2_500_000)).accel[0]);
            imu.feed([0.0; 3], [0.0; 3], dt);
        }
        let peak = out.iter().copied().fold(0.0, f64::max);
        // Two filter stages bring it to about 23 m/s^2; one alone would leave about 47.
        assert!(peak < 0.3 * 100.0, "peak {peak:.1} of a 100 m/s^2 spike");
        let lasting = out.iter().filter(|a| **a > 0.1 * peak).count();
        assert!(lasting >= 3, "the bump lasts {lasting} samples: {out:?}");
        // The impulse is kept: the area under the output equals the input's (100 * dt).
        let area: f64 = out.iter().sum::<f64>() * dt;
        assert!((area - 100.0 * dt).abs() < 0.1 * 100.0 * dt, "area {area}");
    }

    #[test]
    fn a_sustained_reading_beyond_the_range_saturates_at_the_range() {
        let dt = 1.0 / 400.0;
        let mut imu = ideal();
        for _ in 0..400 {
            imu.feed([40.0 * 9.81, -2.0, 9.81], [0.0, 0.0, 50.0], dt);
        }
        let s = imu.sample(SimTime(1_000_000_000));
        let p = ImuParams::default();
        assert_eq!(s.accel[0], p.accel_range);
        assert!((s.accel[1] + 2.0).abs() < 1e-6 && (s.accel[2] - 9.81).abs() < 1e-6);
        assert_eq!(s.gyro[2], p.gyro_range);
    }
}
