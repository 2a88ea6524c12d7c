# The planning models on a track they were not compared on: race mode on the oval, true state,
# both directions, without retuning anything (vehicles/README.md).
description: Planning models on the oval, race mode, true state, both directions.
base: ../oval-race-truth.yaml
grid:
  controller.model:
    - ../vehicles/autorally-single-track.yaml
    - ../vehicles/autorally-single-track-limit.yaml
    - ../vehicles/autorally-network.json
  direction: [counter_clockwise, clockwise]
seeds: 3
overrides:
  laps: 3
  duration_s: 90
