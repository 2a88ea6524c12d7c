# CI: the vision stack (camera, the ed-r-s network, the particle filter, MPPI) with the default
# latencies drives gtarf at 6 m/s: the default scenario as shipped (three laps), four seeds (its
# bits depend on the CPU: see scenarios/README.md). Three laps, not one: a one-lap mean error
# spreads 0.22 to 0.36 m over seeds 1 to 4, three laps 0.26 to 0.29 m (with the network
# before the race dataset; with today's, three laps give 0.19 to 0.24 m).
extends: ../gtarf-6ms-pf-edrs.yaml
seeds: 4
output: { plot: false }
assert:
  min_laps: 1
  max_crashes: 0
  filter_never_lost: true
  max_position_error_mean_m: 0.35
