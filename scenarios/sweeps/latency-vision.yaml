# The same on the vision stack: camera, ED-R-S, the particle filter and MPPI in race mode, two
# laps of gtarf, the controller's latency from none to 240 ms (the default is 20 ms), two seeds,
# with the shipped race settings (single-track planning, the wheel-lock gate).
description: Controller latency against lap time and crash rate, race mode on the vision stack (gtarf, ED-R-S).
base: ../gtarf-race-pf-edrs.yaml
grid:
  latency.controller_ms: [0, 20, 40, 80, 120, 160, 240]
seeds: 2
overrides:
  laps: 2
  duration_s: 120
