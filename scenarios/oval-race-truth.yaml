# Race mode on the true state: the speed cost is |v - 25 m/s|, so MPPI drives at the limit.
description: Three laps of the oval in race mode with the true state.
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
  mode: ground_truth
