# CI: race mode on the true state, oval, two laps, two seeds.
extends: ../oval-race-truth.yaml
laps: 2
seeds: 2
