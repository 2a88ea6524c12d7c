# CI: a 1 s camera blackout on the straight on the vision stack (ED-R-S) with the image guard
# on is survived. Four seeds: the p95 error after the blackout varies from seed to seed, and
# between machines where the network's bits differ (AVX2 and AVX-512), far more than the mean.
extends: ../faults/vision/camera-blackout-straight-guard.yaml
name: gtarf-blackout-vision-guard
seeds: 4
output: { plot: false }
