# The Slurm smoke sweep of run-local.sh: the particle sweep cut to three particle counts, two
# seeds and four simulated seconds a run, so that a one-node cluster runs it in seconds while
# each array task still has several runs (one can be stopped part-way and resumed).
description: Particle count against position error on gtarf at 6 m/s (oracle perception), four seconds a run.
base: ../../scenarios/gtarf-6ms-pf-oracle.yaml
grid:
  estimation.particle_filter.particles: [100, 400, 1600]
seeds: 2
overrides:
  laps: null
  duration_s: 4
