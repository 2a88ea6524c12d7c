# The vision stack: the camera's frames through the ed-r-s network (run by tract) into the
# particle filter, MPPI on the filter's estimate. Three laps of gtarf at a 6 m/s target.
extends: gtarf-6ms-pf-oracle.yaml
description: Three laps of gtarf at 6 m/s on the particle filter fed by the ed-r-s network.
estimation:
  perception:
    mode: onnx
    onnx: { model: ../models/ed-r-s.onnx }
