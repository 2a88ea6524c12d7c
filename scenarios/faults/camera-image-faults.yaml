# Proves: exposure, glare and sensor-noise faults reach the camera frames at their times (look at
# results/camera-image-faults/frames.png). With oracle perception the estimator does not see
# them: drive this with network perception to test the network against them.
extends: ../gtarf-6ms-pf-oracle.yaml
description: Over-exposure, glare and sensor noise on the camera frames, one after the other.
laps: 1
output: { save_frames: true, frames_every: 2 }
faults:
  - kind: camera_exposure
    at: { time_s: 5.0 }
    duration_s: 2.0
    gain: 3.0
  - kind: camera_glare
    at: { time_s: 10.0 }
    duration_s: 2.0
    strength: 0.6
  - kind: camera_noise
    at: { time_s: 15.0 }
    duration_s: 2.0
    std: 25.0
assert:
  min_laps: 1
  max_crashes: 0
