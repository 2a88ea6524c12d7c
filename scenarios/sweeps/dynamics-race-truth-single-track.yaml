# The single-track rows of dynamics-race-truth.yaml, re-run after the planning model's walking-pace
# terms, the reverse and the recovery (issue 19): every failure there was a slide to a standstill.
description: "The two single-track planning models, race mode, truth (gtarf, both directions): the rows of dynamics-race-truth.yaml that the standstill fix changed."
base: ../gtarf-race-truth.yaml
grid:
  controller.model:
    - ../vehicles/autorally-single-track.yaml
    - ../vehicles/autorally-single-track-limit.yaml
  direction: [counter_clockwise, clockwise]
seeds: 5
overrides:
  laps: 5
  duration_s: 200
