# Planning model identified from simulator data; regenerate with the command below.
params:
  mass: 23.9
  yaw_inertia: 1.5897136
  lf: 0.31
  lr: 0.26
  cg_height: 0.14
  mu: 0.73859584
  tire_b: 10.14328
  tire_c: 1.6380957
  slide_ratio: 0.80060923
  drive_force: 195.66869
  no_load_speed: 29.349407
  brake_force: 177.61064
  brake_front_share: 0.6
  drag: 0.025166975
  max_steer: 0.36651915
  steer_rate: 13.503556
  substeps: 2
identification:
  command: rally identify --seconds 240 --seed 1 --evals 4000
  samples: 12000
  rms_before: 0.37313724
  rms_after: 0.27516073
