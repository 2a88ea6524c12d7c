# CI: the particle filter with oracle perception drives gtarf at 6 m/s, one lap, two seeds.
extends: ../gtarf-6ms-pf-oracle.yaml
laps: 1
seeds: 2
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_position_error_mean_m: 0.3
