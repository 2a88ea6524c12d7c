# Race mode on the particle filter's estimate with oracle perception.
description: Five laps of gtarf in race mode on the particle filter with oracle perception.
track: ../tracks/gtarf.yaml
seed: 1
laps: 5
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
    # Hard braking at the limit: the front wheels slip and read slow by metres a second. The
    # one-sided wheel likelihood keeps the estimate from falling behind the car under the brakes
    # (scenarios/README.md; docs/sweeps/filter-wheels-vision-race/: the vision stack lost the
    # car in 5 of 10 race runs on generated tracks with the paper's likelihood, in none with
    # this one).
    wheel_model: front_axle
    wheel_slip_sigma: 10.0
