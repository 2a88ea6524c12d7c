# CI: MPPI on the true state, gtarf clockwise, 6 m/s target, one lap, two seeds.
extends: ../gtarf-cw-6ms-truth.yaml
laps: 1
seeds: 2
