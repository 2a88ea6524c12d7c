# Race mode on the true state: the speed cost is |v - 25 m/s|, so MPPI drives at the limit.
description: Three laps of the oval in race mode with the true state.
track: ../tracks/oval.yaml
seed: 1
laps: 3
objective:
  race: 25.0
estimation:
  mode: ground_truth
