# The same on the vision stack: camera, ED-R-S, the particle filter and MPPI in race mode, two
# laps of gtarf, the controller's latency from none to 120 ms (the default is 20 ms), two seeds.
description: Controller latency against lap time and crash rate, race mode on the vision stack (gtarf, ED-R-S).
base: ../gtarf-race-pf-edrs.yaml
grid:
  latency.controller_ms: [0, 20, 40, 80, 120]
seeds: 2
overrides:
  # The single-track model the table in docs/sweeps/latency-vision/ was measured with (the
  # scenario's own default is now the learned network).
  controller.model: ../vehicles/autorally-single-track.yaml
  # The paper's wheel likelihood the table was measured with (the race scenarios now let the
  # front wheels read slow under the brakes: scenarios/README.md).
  estimation.particle_filter.wheel_model: body_forward
  estimation.particle_filter.wheel_slip_sigma: 2.5
  laps: 2
  duration_s: 120
