# Planning model identified from simulator data; regenerate with the command below.
params:
  mass: 23.9
  yaw_inertia: 1.6204644
  lf: 0.31
  lr: 0.26
  cg_height: 0.14
  mu: 0.8770774
  tire_b: 10.204038
  tire_c: 1.5633914
  slide_ratio: 0.3706376
  spin_slip: 0.4472326
  drive_force: 258.35452
  no_load_speed: 28.586512
  brake_force: 246.00623
  brake_front_share: 0.6
  drag: 0.017222678
  max_steer: 0.36651915
  steer_rate: 12.581474
  substeps: 2
  # Reverse as the car's speed controller has it (the car's values, not identified).
  reverse_below: 0.3
  reverse_share: 0.5
  reverse_speed: 4.0
identification:
  command: rally identify --data data/sysid --seed 1 --evals 4000
  samples: 34481
  rms_before: 0.2275762
  rms_after: 0.12643602
  cornering_limit:
    radius_m: 10.0
    car_g: 0.822613
    model_g: 0.82078004
