# Tracks the stack has never seen: the true-state stack in race mode and at 6 m/s on 20 generated
# tracks, two laps each. Stalls and crashes are counted apart (docs/sweeps/generality-truth/).
# The tracks' seeds drawn at random
# on 2026-12-21, after all tuning (the generator on seeds 1 to 100; stalls, recovery and the
# filter's wheel likelihood on gtarf, the oval, seeds 1001 to 1020 and 2001 to 2010; the shipped
# networks trained on generated tracks 5001 to 5008 and 7001 to 7006, and checked on the 20 tracks
# of the earlier draw, docs/sweeps/generality.md):
# `python3 -c "import secrets; print(sorted(secrets.randbelow(900000) + 100000 for _ in range(20)))"`
description: Truth-state stack, race mode and 6 m/s, on 20 generated tracks.
base: ../gtarf-race-truth.yaml
grid:
  objective: [{ race: 25.0 }, { target_speed_mps: 6.0 }]
  track.generate.seed: [107464, 108811, 131581, 142396, 162959, 183861, 211662, 286580, 319298, 355709, 413115, 422793, 562118, 608551, 626944, 674031, 794736, 811011, 837475, 920921]
seeds: 1
overrides:
  track: { generate: { seed: 107464 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
