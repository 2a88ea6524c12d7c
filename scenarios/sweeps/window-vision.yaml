# How much of the network's local map the particle filter's image update compares, on the
# default vision scenario (gtarf-6ms-pf-edrs.yaml: three laps of gtarf at 6 m/s, ED-R-S, 6400
# particles), five seeds each: every pixel of the 40 x 56 map, the 35 rows nearest the car
# across its whole width, and the paper's 35 x 25 crop (35 rows from the car, 25 columns
# centred). The image update is the filter's largest cost and scales with the pixels compared;
# this is the speed-against-accuracy figure behind the default (docs/sweeps/window-vision/).
description: The image update's window (all 40 x 56 pixels, the nearest 35 rows, the paper's 35 x 25 crop) on the vision stack at 6 m/s.
base: ../gtarf-6ms-pf-edrs.yaml
grid:
  estimation.particle_filter.window:
    - { rows: 56, cols: 40 }
    - { rows: 35, cols: 40 }
    - { rows: 35, cols: 25 }
seeds: 5
overrides:
  output: { plot: false }
