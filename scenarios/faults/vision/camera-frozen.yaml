# The fault of ../camera-frozen.yaml on the vision stack: camera frames through the ED-R-S network into the
# particle filter (the guard off: the paper's stack), with the same assertions.
extends: ../camera-frozen.yaml
name: vision-camera-frozen
description: ../camera-frozen.yaml on the vision stack (ED-R-S).
estimation:
  perception:
    mode: onnx
    onnx: { model: ../../../models/ed-r-s.onnx }
