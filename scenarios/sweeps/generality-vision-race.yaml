# Tracks the stack has never seen, on the vision stack in race mode: camera + ED-R-S + particle
# filter + MPPI (the learned dynamics network, as gtarf-race-pf-edrs.yaml) on the 20 generated
# tracks of generality-truth.yaml (its seeds were drawn after all tuning), two laps each
# (docs/sweeps/generality-vision-race/).
description: Vision stack in race mode on 20 generated tracks.
base: ../gtarf-race-pf-edrs.yaml
grid:
  track.generate.seed: [141311, 280714, 343562, 365907, 398413, 451196, 540520, 607610, 626414, 661051, 692731, 693172, 697482, 802319, 822460, 923594, 929880, 954768, 958167, 999838]
seeds: 1
overrides:
  track: { generate: { seed: 141311 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
