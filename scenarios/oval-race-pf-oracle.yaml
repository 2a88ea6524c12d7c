# Race mode on the particle filter's estimate with oracle perception.
description: Three laps of the oval in race mode on the particle filter with oracle perception.
track: ../tracks/oval.yaml
seed: 1
laps: 3
objective:
  race: 25.0
controller:
  mppi:
    # Smooth exploration (scenarios/README.md): white noise at 50 Hz is mostly filtered away by
    # the steering servo and the tyres, so at the limit MPPI would hardly try a throttle held
    # open or a committed slide.
    noise_correlation_s: 0.1
estimation:
  mode: particle_filter
  particle_filter:
    particles: 6400
    # Every pixel of the local map, not the default 35 x 25 crop, as every race scenario: at race
    # speed the far rows are the look-ahead the filter places the car with (measured on gtarf's
    # race vision scenario: gtarf-race-pf-oracle.yaml, docs/sweeps/window-vision/).
    window: { rows: 56, cols: 40 }
