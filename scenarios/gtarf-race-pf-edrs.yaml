# The vision stack in race mode: the ed-r-s network, the particle filter and MPPI, five laps.
extends: gtarf-race-pf-oracle.yaml
description: Five laps of gtarf in race mode on the particle filter fed by the ed-r-s network.
estimation:
  perception:
    mode: onnx
    onnx: { model: ../models/ed-r-s.onnx }
# Planning with the default single-track model, as the truth-state race scenario: with the
# wheel-lock gate the filter tracks the car through the braking zones, and its best laps are
# within -0.6 to +0.6% of the truth-state laps (seeds 1 to 5 on an AVX2 machine; models/README.md,
# which also has the 3.4 s in which seed 2 loses the filter there, and an AVX-512 machine's runs,
# never lost). The learned network, the choice before the gate, drove about 4 s a lap slower.
