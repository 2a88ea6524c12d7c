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
    # The front wheels at the limit. Off the brakes they roll freely and read the front axle's
    # velocity along their own heading (`front_wheel`, with the servo's steering angle), to
    # about 0.1 m/s in bends and slides alike, so the wheel term is tight both ways (sigma
    # 0.5 m/s). Under the brakes they slip and read slow by metres a second, and lock: there the
    # slow side is wide (2.5, the paper's) and the wheel-lock gate keeps the samples of locked
    # wheels out and carries the particles' speeds through the lock with the IMU. The speed
    # diffusion is the one chosen with the gate (scenarios/README.md; vision stack, single-track planning,
    # seeds 1 to 5, 5 laps each: mean error 0.10 to 0.14 m and never lost, where the front
    # axle's speed with the wide 2.5 both ways gave 0.20 to 0.31 m and, with the AVX2 kernels,
    # lost seed 2 for 3.4 s after a slide).
    wheel_model: front_wheel
    wheel_sigma: 0.5
    wheel_slip_sigma: 2.5
    wheel_slip_sigma_braking_only: true
    sigma_v: 0.4
    wheel_lock_gate: { margin_mps: 1.5, max_hold_s: 1.0 }
    # Every pixel of the local map, not the default 35 x 25 crop: at race speed the far rows are
    # the look-ahead the filter places the car with (vision stack, seeds 1 to 5 on an AVX-512
    # machine: 0.232 m of mean error with every pixel, 0.289 m and one spin with the crop;
    # docs/sweeps/window-vision/).
    window: { rows: 56, cols: 40 }
