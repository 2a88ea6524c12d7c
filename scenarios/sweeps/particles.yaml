# How many particles does the filter need, and what do they cost? One lap of gtarf at a 6 m/s
# target with oracle perception, 100 to 25600 particles, five seeds each.
description: Particle count against position error, crash rate and compute on gtarf at 6 m/s (oracle perception).
base: ../gtarf-6ms-pf-oracle.yaml
grid:
  estimation.particle_filter.particles: [100, 400, 1600, 6400, 25600]
seeds: 5
overrides:
  laps: 1
  # The filter compares the whole 40 x 56 map here (the figures in docs/sweeps/particles were
  # measured so); the default is the paper's 35 x 25 crop nearest the car.
  estimation.particle_filter.window.rows: 56
  estimation.particle_filter.window.cols: 40
