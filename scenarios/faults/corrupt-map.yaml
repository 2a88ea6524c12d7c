# Proves: 2 s of badly corrupted network output (noise of 0.4 on every pixel) in the sweeper does
# not lose the car.
extends: ../gtarf-6ms-pf-oracle.yaml
description: Perception output corrupted with noise 0.4 for 2 s.
laps: 1
faults:
  - kind: corrupt_map
    mode: noise
    amount: 0.4
    at: { lap: 1, s_m: 55.0 }
    duration_s: 2.0
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_recovery_s: 2.0
