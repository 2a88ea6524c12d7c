# Three recorded drives of the default vision scenario (seeds 1 to 3) for off-policy comparisons:
#   rally run scenarios/replay/drives-6ms-edrs.yaml --out results/drives
#   rally replay results/drives --scenario scenarios/gtarf-6ms-pf-eds.yaml \
#       --scenario scenarios/gtarf-6ms-pf-oracle.yaml \
#       --variant "1600:estimation.particle_filter.particles=1600"
# (docs/record/README.md has the table this gives).
extends: ../gtarf-6ms-pf-edrs.yaml
name: drives-6ms-edrs
description: The default vision scenario on seeds 1 to 3, recorded.
seeds: 3
output: { record: true }
