# CI: the vision stack (camera, the ed-r-s network, the particle filter, MPPI) with the default
# latencies drives gtarf at 6 m/s, one lap, four seeds (its bits depend on the CPU: see scenarios/README.md).
extends: ../gtarf-6ms-pf-edrs.yaml
laps: 1
seeds: 4
output: { plot: false }
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_position_error_mean_m: 0.35
