# The latency table on the true state without the paper's lesson A: MPPI plans from the state as
# it arrived, not carried forward to when its command takes effect. Race mode, two laps of gtarf,
# the controller's latency from none to 240 ms, two seeds: where lag alone starts to crash the car,
# against latency-truth.yaml, which carries the state forward.
description: Controller latency against lap time and crash rate, race mode on the true state without carrying the state forward (gtarf).
base: ../gtarf-race-truth.yaml
grid:
  latency.controller_ms: [0, 20, 40, 80, 120, 160, 240]
seeds: 2
overrides:
  laps: 2
  duration_s: 120
  controller:
    predict_to_effect: false
