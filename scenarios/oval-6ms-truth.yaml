# MPPI on the true state on the oval at a 6 m/s target: the controller's baseline.
description: Two laps of the oval at a 6 m/s target with the true state (the GPS-like baseline).
track: ../tracks/oval.yaml
seed: 1
laps: 2
objective:
  target_speed_mps: 6.0
estimation:
  mode: ground_truth
