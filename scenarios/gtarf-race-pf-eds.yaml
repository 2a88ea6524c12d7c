# The vision stack in race mode: the ed-s network, the particle filter and MPPI, five laps.
extends: gtarf-race-pf-oracle.yaml
description: Five laps of gtarf in race mode on the particle filter fed by the ed-s network.
estimation:
  perception:
    mode: onnx
    onnx: { model: ../models/ed-s.onnx }
