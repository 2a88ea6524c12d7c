# Proves: a 20 m mud patch (friction 0.6) in the sweeper, met at 6 m/s on the true state, is
# driven through without a crash and costs under 3 s of lap time.
extends: ../gtarf-6ms-truth.yaml
description: Mud (friction 0.6) from 45 to 65 m past the start line.
laps: 1
faults:
  - kind: mud
    friction: 0.6
    from_m: 45.0
    to_m: 65.0
assert:
  min_laps: 1
  max_crashes: 0
  max_lap_time_s: 34.0
