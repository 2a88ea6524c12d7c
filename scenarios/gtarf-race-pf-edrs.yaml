# The vision stack in race mode: the ed-r-s network, the particle filter and MPPI, five laps.
extends: gtarf-race-pf-oracle.yaml
description: Five laps of gtarf in race mode on the particle filter fed by the ed-r-s network.
estimation:
  perception:
    mode: onnx
    onnx: { model: ../models/ed-r-s.onnx }
# Planning with the default single-track model, as the truth-state race scenario: with the race
# filter settings (the steered front wheels' model, tight off the brakes, and the wheel-lock
# gate) the filter tracks the car through the slides and the braking zones, never lost on seeds
# 1 to 10 with the AVX2 or the AVX-512 kernels, and its best laps are within -2.0 to +0.7% of the
# truth-state laps on seeds 1 to 5 (models/README.md; with the front axle's model, seed 2 lost
# the filter for 3.4 s on the AVX2 kernels). The learned network, the choice before the gate,
# drove about 4 s a lap slower.
