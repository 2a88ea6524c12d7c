# Proves: the car moved 0.6 m sideways and turned 10 deg in an instant (a kidnapping) is found
# again by the filter within 2 s.
extends: ../gtarf-6ms-pf-oracle.yaml
description: The car jumps 0.6 m left and 10 deg at 12 s.
laps: 1
faults:
  - kind: kidnap
    target: vehicle
    at: { time_s: 12.0 }
    offset: [0.0, 0.6, 10.0]
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_recovery_s: 2.0
