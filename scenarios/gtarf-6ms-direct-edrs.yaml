# The paper's comparison: MPPI planning directly on the ED-R-S network's egocentric output (with
# the true velocities, as the paper did) instead of on the particle filter's pose in the
# schematic map. The filter still runs, for scoring.
extends: gtarf-6ms-pf-edrs.yaml
description: Three laps of gtarf at 6 m/s planning directly on the ED-R-S cost map.
controller:
  planning_map: direct
