# The vision stack in race mode: the ed-r-s network, the particle filter and MPPI, five laps.
extends: gtarf-race-pf-oracle.yaml
description: Five laps of gtarf in race mode on the particle filter fed by the ed-r-s network.
estimation:
  perception:
    mode: onnx
    onnx: { model: ../models/ed-r-s.onnx }
controller:
  # The fastest planning model without a crash on this stack in race mode: the learned network
  # (vehicles/README.md; seeds 1 to 5, both directions, 2 laps: no crash in 10 runs, where the
  # single-track models crashed in 2 and 1). It is about 4 s a lap slower than they are.
  model: ../vehicles/autorally-network.json
