# Proves: cost maps 100 ms late for 10 s (a slow network) keep the filter within 1 m on average.
extends: ../gtarf-6ms-pf-oracle.yaml
description: +100 ms perception latency from 5 to 15 s.
laps: 1
faults:
  - kind: latency
    stage: perception
    latency_ms: 100.0
    at: { time_s: 5.0 }
    duration_s: 10.0
  - kind: latency
    stage: estimation
    latency_ms: 20.0
    at: { time_s: 20.0 }
    duration_s: 5.0
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_position_error_mean_m: 1.0
