# Race mode on the true state: the speed cost is |v - 25 m/s|, so MPPI drives at the limit.
description: Five laps of gtarf in race mode with the true state.
track: ../tracks/gtarf.yaml
seed: 1
laps: 5
objective:
  race: 25.0
estimation:
  mode: ground_truth
