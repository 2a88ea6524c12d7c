# Tracks the stack has never seen, on the vision stack: camera + ED-R-S (trained on gtarf only)
# + particle filter + MPPI at 6 m/s on the 20 generated tracks of generality-truth.yaml (its
# seeds were drawn after all tuning), two laps each (docs/sweeps/generality-vision/).
description: Vision stack at 6 m/s on 20 generated tracks.
base: ../gtarf-6ms-pf-edrs.yaml
grid:
  track.generate.seed: [141311, 280714, 343562, 365907, 398413, 451196, 540520, 607610, 626414, 661051, 692731, 693172, 697482, 802319, 822460, 923594, 929880, 954768, 958167, 999838]
seeds: 1
overrides:
  track: { generate: { seed: 141311 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
