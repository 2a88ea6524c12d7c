# Race mode on the particle filter's estimate with oracle perception.
description: Five laps of gtarf in race mode on the particle filter with oracle perception.
track: ../tracks/gtarf.yaml
seed: 1
laps: 5
objective:
  race: 25.0
estimation:
  mode: particle_filter
  particle_filter:
    particles: 6400
