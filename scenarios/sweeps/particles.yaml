# How many particles does the filter need, and what do they cost? One lap of gtarf at a 6 m/s
# target with oracle perception, 100 to 25600 particles, five seeds each.
description: Particle count against position error, crash rate and compute on gtarf at 6 m/s (oracle perception).
base: ../gtarf-6ms-pf-oracle.yaml
grid:
  estimation.particle_filter.particles: [100, 400, 1600, 6400, 25600]
seeds: 5
overrides:
  laps: 1
