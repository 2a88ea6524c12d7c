# Tracks the stack has never seen, on the vision stack: camera + ED-R-S
# + particle filter + MPPI at 6 m/s on the 20 generated tracks of generality-truth.yaml (its
# seeds were drawn after all tuning), two laps each (docs/sweeps/generality-vision/).
description: Vision stack at 6 m/s on 20 generated tracks.
base: ../gtarf-6ms-pf-edrs.yaml
grid:
  track.generate.seed: [193151, 234107, 249578, 362690, 376892, 421677, 490167, 497753, 549291, 562773, 734398, 736005, 798955, 807198, 823906, 855618, 945321, 955226, 968406, 986231]
seeds: 1
overrides:
  track: { generate: { seed: 193151 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
