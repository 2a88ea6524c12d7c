# Proves: wheel speeds 5% high (a wrong tyre radius) for the whole lap bias the filter's speed but
# the camera keeps it on the car.
extends: ../gtarf-6ms-pf-oracle.yaml
description: Wheel speeds scaled by 1.05 from the start.
laps: 1
faults:
  - kind: wheel_scale
    scale: 1.05
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_position_error_mean_m: 0.6
