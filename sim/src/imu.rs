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
