# Proves: the filter's belief thrown 1.5 m forward and 0.5 m left re-converges on the car within
# 3 s without a crash.
extends: ../gtarf-6ms-pf-oracle.yaml
description: The estimate jumps 1.5 m forward, 0.5 m left at 10 s.
laps: 1
faults:
  - kind: kidnap
    target: estimate
    at: { time_s: 10.0 }
    offset: [1.5, 0.5, 0.0]
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_recovery_s: 3.0
