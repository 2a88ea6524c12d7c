# MPPI as AutoRally runs it: state feedback along the plan between optimisations (the paper's
# lesson C) and information-theoretic MPPI's control-cost term, each on and off, at the default
# controller latency (20 ms) and at 80 ms, race mode on the true state, two laps of gtarf.
description: Feedback gains and the control-cost term against controller latency, race mode on the true state (gtarf).
base: ../gtarf-race-truth.yaml
grid:
  latency.controller_ms: [20, 80]
  controller.feedback.enabled: [false, true]
  controller.mppi.control_cost: [false, true]
seeds: 2
overrides:
  laps: 2
  duration_s: 120
