# Tracks the stack has never seen, on the vision stack: camera + ED-R-S (trained on gtarf only)
# + particle filter + MPPI at 6 m/s on the 20 generated tracks of generality-truth.yaml (seeds
# 1001 to 1020), two laps each (docs/sweeps/generality-vision/).
description: Vision stack at 6 m/s on 20 generated tracks.
base: ../gtarf-6ms-pf-edrs.yaml
grid:
  track.generate.seed: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012, 1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
seeds: 1
overrides:
  track: { generate: { seed: 1001 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
