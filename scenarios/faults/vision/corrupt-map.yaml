# The fault of ../corrupt-map.yaml on the vision stack: camera frames through the ED-R-S network into the
# particle filter (the guard off: the paper's stack), with the same assertions.
extends: ../corrupt-map.yaml
name: vision-corrupt-map
description: ../corrupt-map.yaml on the vision stack (ED-R-S).
estimation:
  perception:
    mode: onnx
    onnx: { model: ../../../models/ed-r-s.onnx }
