# CI: MPPI on the true state, gtarf counter-clockwise, 6 m/s target, one lap, two seeds.
extends: ../gtarf-6ms-truth.yaml
laps: 1
seeds: 2
