# Proves: half a second without IMU samples (no propagation) is survived: the filter catches up on
# the camera when the samples return.
extends: ../gtarf-6ms-pf-oracle.yaml
description: 0.5 s IMU dropout on the straight.
laps: 1
faults:
  - kind: imu_dropout
    at: { lap: 1, s_m: 10.0 }
    duration_s: 0.5
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_recovery_s: 3.0
