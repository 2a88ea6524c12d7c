# A candidate for the race scenarios' filter settings on the vision stack (gtarf-race-pf-edrs.yaml)
# against the shipped ones, on the 10 generated tracks kept for tuning the wheel likelihood
# (2001 to 2010; the generality sweeps drive other seeds), two laps each: less speed diffusion
# and a tighter slow side of the wheel likelihood, which did best when recorded race drives were
# replayed off-policy (docs/sweeps/generality.md). Not shipped.
description: Race-mode filter settings on the vision stack, tuning tracks 2001 to 2010.
base: ../gtarf-race-pf-edrs.yaml
grid:
  estimation.particle_filter:
    # Laid over the race scenarios' filter settings; no gate, the front axle's model and the
    # fast side then (2.5 everywhere), as when measured (the race scenarios now read the steered
    # wheels).
    - { sigma_v: 0.75, wheel_slip_sigma: 10.0, wheel_lock_gate: null, wheel_model: front_axle, wheel_sigma: 2.5, wheel_slip_sigma_braking_only: false }
    - { sigma_v: 0.4, wheel_slip_sigma: 2.5, wheel_lock_gate: null, wheel_model: front_axle, wheel_sigma: 2.5, wheel_slip_sigma_braking_only: false }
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
