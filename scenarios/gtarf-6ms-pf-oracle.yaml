# MPPI on the particle filter's estimate, the filter fed by oracle perception (the true local
# cost map): estimation and control tested without the network.
description: Three laps of gtarf at a 6 m/s target on the particle filter with oracle perception.
track: ../tracks/gtarf.yaml
seed: 1
laps: 3
objective:
  target_speed_mps: 6.0
estimation:
  mode: particle_filter
  particle_filter:
    particles: 6400
