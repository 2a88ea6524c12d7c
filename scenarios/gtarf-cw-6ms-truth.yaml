# MPPI on the true state on gtarf at a 6 m/s target: the controller's baseline.
description: Three laps of gtarf, clockwise, at a 6 m/s target with the true state (the GPS-like baseline).
track: ../tracks/gtarf.yaml
seed: 1
direction: clockwise
laps: 3
objective:
  target_speed_mps: 6.0
estimation:
  mode: ground_truth
