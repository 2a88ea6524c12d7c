# Fails today: the 1 s camera blackout on the straight (../camera-blackout-straight.yaml) on the
# vision stack. The network turns the black frames into confident, wrong cost maps, the filter
# weights the particles by them and follows them off the car, and the car hits the barrier
# about a second after the blackout starts (seeds 1 to 5: a crash on every seed, position error
# up to 4.3 to 5.6 m; docs/faults/table.md). With the image guard on
# (../vision/camera-blackout-straight-guard.yaml) the filter skips the black frames and the run
# passes on seeds 1 to 5.
extends: ../camera-blackout-straight.yaml
name: vision-camera-blackout-straight
description: ../camera-blackout-straight.yaml on the vision stack (ED-R-S); fails today.
estimation:
  perception:
    mode: onnx
    onnx: { model: ../../../models/ed-r-s.onnx }
