# Proves: with the image guard on, the 1 s camera blackout on the straight is survived on the
# vision stack (ED-R-S): the black frames' maps never reach the filter, which goes on with the
# IMU and the wheel speeds; no crash, never lost, back within 1 m at once (seeds 1 to 4 in the
# CI suite, ../../ci/gtarf-blackout-vision-guard.yaml, and seed 5 in tests/vision_loop.rs). Without the guard the same run crashes
# (../known-failures/vision-camera-blackout-straight.yaml).
extends: ../camera-blackout-straight.yaml
name: vision-camera-blackout-straight-guard
description: ../camera-blackout-straight.yaml on the vision stack with the image guard.
estimation:
  perception:
    mode: onnx
    onnx: { model: ../../../models/ed-r-s.onnx }
  image_guard: { enabled: true }
