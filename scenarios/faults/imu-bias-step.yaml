# Proves: a step of 0.3 m/s^2 accelerometer and 0.02 rad/s gyro bias 10 s into the lap is
# absorbed by the camera and wheel terms: the filter stays within 0.5 m on average.
extends: ../gtarf-6ms-pf-oracle.yaml
description: IMU bias step (0.3 m/s^2, 0.02 rad/s) from 10 s on.
laps: 1
faults:
  - kind: imu_bias
    at: { time_s: 10.0 }
    accel: [0.3, 0.0, 0.0]
    gyro: [0.0, 0.0, 0.02]
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_position_error_mean_m: 0.5
