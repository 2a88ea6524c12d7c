# The vision stack in race mode: the ed-r-s network, the particle filter and MPPI, five laps.
extends: gtarf-race-pf-oracle.yaml
description: Five laps of gtarf in race mode on the particle filter fed by the ed-r-s network.
estimation:
  perception:
    mode: onnx
    onnx: { model: ../models/ed-r-s.onnx }
