# CI: the vision stack in race mode (camera, ED-R-S, the particle filter with the wheel-lock
# gate, MPPI on the single-track model), one lap of gtarf on four seeds. Four seeds, as the
# other vision scenarios: the network's bits differ between machines (AVX2 and AVX-512), so the
# check compares the figures within the seeds' spread. One lap keeps CI's time. A lap's mean
# position error spreads more in race mode than at 6 m/s (0.10 to 0.18 m on seeds 1 to 4 with
# the AVX2 kernels; 0.10 to 0.14 m over five laps on seeds 1 to 5), so the run's own bound is
# 0.5 m, a filter clearly off the car; the check against the baseline is what catches a smaller
# regression.
extends: ../gtarf-race-pf-edrs.yaml
laps: 1
seeds: 4
output: { plot: false }
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_position_error_mean_m: 0.5
