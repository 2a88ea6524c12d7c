# CI: a 1 s camera blackout on the straight is survived on IMU and wheel speeds. Two seeds.
extends: ../faults/camera-blackout-straight.yaml
seeds: 2
