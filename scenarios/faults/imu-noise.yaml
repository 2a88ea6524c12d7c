# Proves: ten times the IMU noise for 5 s does not lose the car.
extends: ../gtarf-6ms-pf-oracle.yaml
description: IMU noise up tenfold (0.5 m/s^2, 0.05 rad/s) for 5 s.
laps: 1
faults:
  - kind: imu_noise
    at: { time_s: 8.0 }
    duration_s: 5.0
    accel_std: 0.5
    gyro_std: 0.05
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_recovery_s: 1.0
