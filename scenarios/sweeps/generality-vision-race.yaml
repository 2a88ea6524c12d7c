# Tracks the stack has never seen, on the vision stack in race mode: camera + ED-R-S + particle
# filter + MPPI (the learned dynamics network, as gtarf-race-pf-edrs.yaml) on the 20 generated
# tracks of generality-truth.yaml (its seeds were drawn after all tuning), two laps each
# (docs/sweeps/generality-vision-race/).
description: Vision stack in race mode on 20 generated tracks.
base: ../gtarf-race-pf-edrs.yaml
grid:
  track.generate.seed: [107464, 108811, 131581, 142396, 162959, 183861, 211662, 286580, 319298, 355709, 413115, 422793, 562118, 608551, 626944, 674031, 794736, 811011, 837475, 920921]
seeds: 1
overrides:
  track: { generate: { seed: 107464 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
