# Which planning model should MPPI use? 6 m/s on gtarf, both directions, on the vision stack (camera, ED-R-S, particle filter),
# for the three planning models in vehicles/: the single-track model identified on random driving,
# the one identified on the limit manoeuvres with the car's cornering limit in its objective, and
# the learned 6-32-32-4 network (vehicles/README.md).
description: Planning models against lap time, top speed, body slip and crash rate, 6 m/s, vision (gtarf, both directions).
base: ../gtarf-6ms-pf-edrs.yaml
grid:
  controller.model:
    - ../vehicles/autorally-single-track.yaml
    - ../vehicles/autorally-single-track-limit.yaml
    - ../vehicles/autorally-network.json
  direction: [counter_clockwise, clockwise]
seeds: 5
overrides:
  laps: 2
  duration_s: 120
