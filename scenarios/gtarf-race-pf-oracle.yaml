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
    # Hard braking at the limit: the front wheels slip and read slow by metres a second, and
    # lock. The front-axle wheel model compares them with the front axle's speed, which they read
    # in a slide; the wheel-lock gate keeps the samples of locked wheels out and carries the
    # particles' speeds through the lock with the IMU; with the locked samples gone, the paper's
    # symmetric likelihood (slip sigma = wheel sigma, 2.5) and less speed diffusion track best
    # (scenarios/README.md; vision stack, single-track planning, seeds 1 to 5, 5 laps each: mean
    # error 0.33 m and one filter lost without the gate, 0.23 m and none with it; the earlier
    # wide slow side, 10 m/s, with the shipped sigma_v of 0.75, lost the car on gtarf).
    wheel_model: front_axle
    sigma_v: 0.4
    wheel_slip_sigma: 2.5
    wheel_lock_gate: { margin_mps: 1.5, max_hold_s: 1.0 }
    # Every pixel of the local map, not the default 35 x 25 crop: at race speed the far rows are
    # the look-ahead the filter places the car with (vision stack, seeds 1 to 5 on an AVX-512
    # machine: 0.232 m of mean error with every pixel, 0.289 m and one spin with the crop;
    # docs/sweeps/window-vision/).
    window: { rows: 56, cols: 40 }
