# Planning model identified from simulator data; regenerate with the command below.
params:
  mass: 23.9
  yaw_inertia: 1.4704614
  lf: 0.31
  lr: 0.26
  cg_height: 0.14
  mu: 0.7308359
  tire_b: 10.177154
  tire_c: 1.5965935
  slide_ratio: 0.5626099
  spin_slip: 0.41815916
  drive_force: 181.93117
  no_load_speed: 37.38924
  brake_force: 158.89767
  brake_front_share: 0.6
  drag: 0.028830837
  max_steer: 0.36651915
  steer_rate: 12.1760435
  substeps: 2
  # Reverse as the car's speed controller has it (the car's values, not identified).
  reverse_below: 0.3
  reverse_share: 0.5
  reverse_speed: 4.0
identification:
  command: rally identify --seconds 240 --seed 1 --evals 4000
  samples: 12000
  rms_before: 0.46718633
  rms_after: 0.25245363
  cornering_limit:
    radius_m: 10.0
    car_g: 0.822613
    model_g: 0.6905627
