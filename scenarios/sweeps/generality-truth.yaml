# Tracks the stack has never seen: the true-state stack in race mode and at 6 m/s on 20 generated
# tracks, two laps each. Stalls and crashes are counted apart (docs/sweeps/generality-truth/).
# The tracks' seeds drawn at random
# on 2026-12-17, after all tuning (the generator on seeds 1 to 100; stalls, recovery and the
# filter's wheel likelihood on gtarf, the oval, seeds 1001 to 1020 and 2001 to 2010):
# `python3 -c "import secrets; print(sorted(secrets.randbelow(900000) + 100000 for _ in range(20)))"`
description: Truth-state stack, race mode and 6 m/s, on 20 generated tracks.
base: ../gtarf-race-truth.yaml
grid:
  objective: [{ race: 25.0 }, { target_speed_mps: 6.0 }]
  track.generate.seed: [141311, 280714, 343562, 365907, 398413, 451196, 540520, 607610, 626414, 661051, 692731, 693172, 697482, 802319, 822460, 923594, 929880, 954768, 958167, 999838]
seeds: 1
overrides:
  track: { generate: { seed: 141311 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
