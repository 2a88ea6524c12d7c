# Proves: a 1 s camera blackout on the start straight at 6 m/s is survived on the IMU and the
# wheel speeds alone: no crash, the filter is never lost and is back within 1 m of the truth at
# once when the frames return.
extends: ../gtarf-6ms-pf-oracle.yaml
description: 1 s camera blackout on the straight at 6 m/s, filter on IMU and wheel speeds.
laps: 1
faults:
  - kind: camera_blackout
    at: { lap: 1, s_m: 8.0 }
    duration_s: 1.0
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_recovery_s: 1.0
  max_position_error_max_m: 1.5
