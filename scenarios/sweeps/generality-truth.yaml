# Tracks the stack has never seen: the true-state stack in race mode and at 6 m/s on 20 generated
# tracks, two laps each. Stalls and crashes are counted apart (docs/sweeps/generality-truth/).
# The tracks' seeds were drawn at random on 2026-12-21 at 04:17, after all tuning (the generator
# on seeds 1 to 100; stalls, recovery and the filter's wheel likelihood on gtarf, the oval, seeds
# 1001 to 1020 and 2001 to 2010; the wheel-lock gate and the race filter settings on gtarf; the
# shipped networks trained on generated tracks 5001 to 5008 and 7001 to 7006; the earlier draws'
# tracks, which settings were checked on, are in docs/sweeps/generality.md):
# `python3 -c "import secrets; print(sorted(secrets.randbelow(900000) + 100000 for _ in range(20)))"`
description: Truth-state stack, race mode and 6 m/s, on 20 generated tracks.
base: ../gtarf-race-truth.yaml
grid:
  objective: [{ race: 25.0 }, { target_speed_mps: 6.0 }]
  track.generate.seed: [193151, 234107, 249578, 362690, 376892, 421677, 490167, 497753, 549291, 562773, 734398, 736005, 798955, 807198, 823906, 855618, 945321, 955226, 968406, 986231]
seeds: 1
overrides:
  track: { generate: { seed: 193151 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
