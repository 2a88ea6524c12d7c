# Planning model identified from simulator data; regenerate with the command below.
params:
  mass: 23.9
  yaw_inertia: 1.3309662
  lf: 0.31
  lr: 0.26
  cg_height: 0.14
  mu: 0.71080214
  tire_b: 11.406526
  tire_c: 1.5782058
  slide_ratio: 0.51843023
  spin_slip: 0.31934884
  drive_force: 175.31393
  no_load_speed: 39.841858
  brake_force: 167.35617
  brake_front_share: 0.6
  drag: 0.029396888
  max_steer: 0.36651915
  steer_rate: 14.064643
  substeps: 2
  # Reverse as the car's speed controller has it (the car's values, not identified).
  reverse_below: 0.3
  reverse_share: 0.5
  reverse_speed: 4.0
identification:
  command: rally identify --seconds 240 --seed 1 --evals 4000
  samples: 12000
  rms_before: 0.52049536
  rms_after: 0.27625865
  cornering_limit:
    radius_m: 10.0
    car_g: 0.822613
    model_g: 0.6749849
