# CI: MPPI on the true state, gtarf clockwise, 6 m/s target, one lap.
extends: ../gtarf-cw-6ms-truth.yaml
laps: 1
