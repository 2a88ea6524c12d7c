# Planning model identified from simulator data; regenerate with the command below.
params:
  mass: 23.9
  yaw_inertia: 1.6872897
  lf: 0.31
  lr: 0.26
  cg_height: 0.14
  mu: 0.8793616
  tire_b: 9.893864
  tire_c: 1.5699326
  slide_ratio: 0.37261808
  spin_slip: 0.41103786
  drive_force: 260.0631
  no_load_speed: 28.023237
  brake_force: 246.6851
  brake_front_share: 0.6
  drag: 0.017976435
  max_steer: 0.36651915
  steer_rate: 13.594476
  substeps: 2
  # Reverse as the car's speed controller has it (the car's values, not identified).
  reverse_below: 0.3
  reverse_share: 0.5
  reverse_speed: 4.0
identification:
  command: rally identify --data data/sysid --seed 1 --evals 4000
  samples: 34481
  rms_before: 0.23299398
  rms_after: 0.12782802
  cornering_limit:
    radius_m: 10.0
    car_g: 0.822613
    model_g: 0.82160795
