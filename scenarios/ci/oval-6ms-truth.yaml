# CI: MPPI on the true state, oval, 6 m/s target, two laps, three seeds.
extends: ../oval-6ms-truth.yaml
laps: 2
seeds: 3
