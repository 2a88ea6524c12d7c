# The fault of ../latency-perception.yaml on the vision stack: camera frames through the ED-R-S network into the
# particle filter (the guard off: the paper's stack), with the same assertions.
extends: ../latency-perception.yaml
name: vision-latency-perception
description: ../latency-perception.yaml on the vision stack (ED-R-S).
estimation:
  perception:
    mode: onnx
    onnx: { model: ../../../models/ed-r-s.onnx }
