# Proves: 40 ms more latency on the controller's commands for the whole lap still drives 6 m/s
# laps without a crash.
extends: ../gtarf-6ms-pf-oracle.yaml
description: +40 ms controller latency.
laps: 1
faults:
  - kind: latency
    stage: controller
    latency_ms: 40.0
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
