//! Sensor-level faults: what a broken or disturbed IMU or wheel encoder delivers.

use msgs::{derive_seed, ImuSample, SplitMix64, WheelSpeeds};

/// Faults on the IMU and the wheel encoders, applied to their samples as they are read.
/// The default is no fault.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorFaults {
    /// Added to the accelerometer's bias, m/s^2 (body frame).
    pub accel_bias_step: [f64; 3],
    /// Added to the gyro's bias, rad/s (body frame).
    pub gyro_bias_step: [f64; 3],
    /// Extra white noise on each accelerometer axis, m/s^2.
    pub accel_extra_noise: f64,
    /// Extra white noise on each gyro axis, rad/s.
    pub gyro_extra_noise: f64,
    /// No IMU samples delivered.
    pub imu_dropout: bool,
    /// No wheel-speed samples delivered.
    pub wheel_dropout: bool,
    /// Wheel speeds multiplied by this (1 when unset; a wrong tyre radius).
    pub wheel_scale: Option<f64>,
}

/// Applies [`SensorFaults`] with its own seeded noise stream.
#[derive(Debug, Clone)]
pub struct SensorFaultInjector {
    /// The faults active now.
    pub faults: SensorFaults,
    rng: SplitMix64,
}

impl SensorFaultInjector {
    /// An injector with no fault active, its noise keyed by the run's `seed`.
    pub fn new(seed: u64) -> Self {
        SensorFaultInjector {
            faults: SensorFaults::default(),
            rng: SplitMix64::new(derive_seed(seed, "sim.sensor_faults")),
        }
    }

    /// The IMU sample as delivered, or `None` during a dropout.
    pub fn imu(&mut self, mut s: ImuSample) -> Option<ImuSample> {
        let f = self.faults;
        if f.imu_dropout {
            return None;
        }
        for k in 0..3 {
            s.accel[k] += f.accel_bias_step[k];
            s.gyro[k] += f.gyro_bias_step[k];
            if f.accel_extra_noise > 0.0 {
                s.accel[k] += f.accel_extra_noise * self.rng.next_normal();
            }
            if f.gyro_extra_noise > 0.0 {
                s.gyro[k] += f.gyro_extra_noise * self.rng.next_normal();
            }
        }
        Some(s)
    }

    /// The wheel speeds as delivered, or `None` during a dropout.
    pub fn wheels(&mut self, mut w: WheelSpeeds) -> Option<WheelSpeeds> {
        if self.faults.wheel_dropout {
            return None;
        }
        if let Some(k) = self.faults.wheel_scale {
            for v in &mut w.speeds {
                *v *= k;
            }
        }
        Some(w)
    }
}
