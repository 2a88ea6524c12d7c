# Which planning model should MPPI use? race mode on gtarf, both directions, on the vision stack (camera, ED-R-S, particle filter),
# for the three planning models in vehicles/: the single-track model identified on random driving,
# the one identified on the limit manoeuvres with the car's cornering limit in its objective, and
# the learned 6-32-32-4 network (vehicles/README.md).
description: Planning models against lap time, top speed, body slip and crash rate, race mode, vision (gtarf, both directions).
base: ../gtarf-race-pf-edrs.yaml
grid:
  controller.model:
    - ../vehicles/autorally-single-track.yaml
    - ../vehicles/autorally-single-track-limit.yaml
    - ../vehicles/autorally-network.json
  direction: [counter_clockwise, clockwise]
seeds: 5
overrides:
  # The paper's wheel likelihood the table was measured with (the race scenarios now let the
  # front wheels read slow under the brakes: scenarios/README.md).
  estimation.particle_filter.wheel_model: body_forward
  estimation.particle_filter.wheel_slip_sigma: 2.5
  estimation.particle_filter.wheel_sigma: 2.5
  estimation.particle_filter.wheel_slip_sigma_braking_only: false
  # ... and the velocity diffusion and no wheel-lock gate, as then (the race scenarios now set
  # both: scenarios/README.md).
  estimation.particle_filter.sigma_v: 0.75
  estimation.particle_filter.wheel_lock_gate: null
  laps: 2
  duration_s: 120
