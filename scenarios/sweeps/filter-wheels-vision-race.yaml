# The particle filter's wheel-speed likelihood in race mode on the vision stack
# (gtarf-race-pf-edrs.yaml), on 10 generated tracks kept for tuning (seeds 2001 to 2010; the
# generality sweeps drive other seeds), two laps each (docs/sweeps/filter-wheels-vision-race/):
# - the paper's: the front wheels' mean speed against |v_x|, Gaussian both ways;
# - one-sided: the wheels may read slow (brake slip) with a sigma of 10 m/s, fast only as the
#   paper's 2.5;
# - one-sided, against the front axle's speed over the ground.
description: The filter's wheel likelihood on the vision stack in race mode, 10 generated tracks.
base: ../gtarf-race-pf-edrs.yaml
grid:
  estimation.particle_filter:
    # Each value is laid over the race scenarios' filter settings (and replaces the whole
    # mapping an override would set); sigma_v, the gate and the fast side (2.5 everywhere) as
    # they were when the table was measured.
    - { wheel_model: body_forward, wheel_slip_sigma: 2.5, sigma_v: 0.75, wheel_lock_gate: null, wheel_sigma: 2.5, wheel_slip_sigma_braking_only: false }
    - { wheel_model: body_forward, wheel_slip_sigma: 10.0, sigma_v: 0.75, wheel_lock_gate: null, wheel_sigma: 2.5, wheel_slip_sigma_braking_only: false }
    - { wheel_model: front_axle, wheel_slip_sigma: 10.0, sigma_v: 0.75, wheel_lock_gate: null, wheel_sigma: 2.5, wheel_slip_sigma_braking_only: false }
  track.generate.seed: [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008, 2009, 2010]
seeds: 1
overrides:
  # The planning model the table was measured with (the race scenarios now plan with the
  # single-track model).
  controller.model: ../vehicles/autorally-network.json
  track: { generate: { seed: 2001 } }
  laps: 2
  duration_s: 90
  output: { plot: false }
