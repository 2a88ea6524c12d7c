# Proves: 2 s without wheel speeds in the sweeper leaves the camera and the IMU enough.
extends: ../gtarf-6ms-pf-oracle.yaml
description: 2 s wheel-speed dropout in a bend.
laps: 1
faults:
  - kind: wheel_dropout
    at: { lap: 1, s_m: 50.0 }
    duration_s: 2.0
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_recovery_s: 1.0
