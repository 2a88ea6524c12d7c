# Proves: half a second of frozen frames (the same cost map again) in the long left sweeper does
# not throw the filter off the car.
extends: ../gtarf-6ms-pf-oracle.yaml
description: 0.5 s of frozen camera frames in a bend at 6 m/s.
laps: 1
faults:
  - kind: camera_frozen
    at: { lap: 1, s_m: 60.0 }
    duration_s: 0.5
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_recovery_s: 2.0
