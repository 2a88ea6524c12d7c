# Global initialisation: the filter starts with particles spread over the whole track and must
# find the car from the IMU, wheel speeds and cost maps while it drives.
description: Global initialisation of the particle filter on gtarf at a 6 m/s target.
track: ../tracks/gtarf.yaml
seed: 1
laps: 1
objective:
  target_speed_mps: 6.0
estimation:
  mode: particle_filter
  particle_filter:
    particles: 6400
    init:
      mode: global
