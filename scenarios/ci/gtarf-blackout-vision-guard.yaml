# CI: a 1 s camera blackout on the straight on the vision stack (ED-R-S) with the image guard
# on is survived. Two seeds.
extends: ../faults/vision/camera-blackout-straight-guard.yaml
name: gtarf-blackout-vision-guard
seeds: 2
output: { plot: false }
