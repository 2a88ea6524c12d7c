# Tracks the stack has never seen: the true-state stack in race mode and at 6 m/s on 20 generated
# tracks (seeds 1001 to 1020, drawn after the generator was tuned on seeds 1 to 100), two laps
# each. Stalls and crashes are counted apart (docs/sweeps/generality-truth/).
description: Truth-state stack, race mode and 6 m/s, on 20 generated tracks.
base: ../gtarf-race-truth.yaml
grid:
  objective: [{ race: 25.0 }, { target_speed_mps: 6.0 }]
  track.generate.seed: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012, 1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
seeds: 1
overrides:
  track: { generate: { seed: 1001 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
