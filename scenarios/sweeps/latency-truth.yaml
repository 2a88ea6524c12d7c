# How much controller latency can the car take at the limit? Race mode on the true state, two
# laps of gtarf, the controller's latency from none to 240 ms (the default is 20 ms), two seeds.
description: Controller latency against lap time and crash rate, race mode on the true state (gtarf).
base: ../gtarf-race-truth.yaml
grid:
  latency.controller_ms: [0, 20, 40, 80, 120, 160, 240]
seeds: 2
overrides:
  laps: 2
  duration_s: 120
