# Race mode on the particle filter's estimate with oracle perception.
description: Three laps of the oval in race mode on the particle filter with oracle perception.
track: ../tracks/oval.yaml
seed: 1
laps: 3
objective:
  race: 25.0
estimation:
  mode: particle_filter
  particle_filter:
    particles: 6400
