# Known failure (a finding, kept to watch): a 20 m patch of deep mud (friction 0.45) in the
# sweeper at 6 m/s. MPPI's planning model assumes the track's friction (0.9); in the mud the car
# slides wide and spins to a stop at the outside edge, pointing 118 deg off the driving
# direction. The recovery from a standstill starts (13.5 s) but cannot turn the car round on
# mud the model takes for 0.9: after 10 s without headway the run ends `stalled` (21.1 s; it used
# to time out with no cause in the verdict). Expected to pass once the controller adapts to the
# surface.
extends: ../mud-patch.yaml
description: Deep mud (friction 0.45) from 45 to 65 m past the start line.
faults:
  - kind: mud
    friction: 0.45
    from_m: 45.0
    to_m: 65.0
