# Known failure (a finding, kept to watch): a 20 m patch of deep mud (friction 0.45) in the sweeper
# at 6 m/s. MPPI's planning model knows only the grip of the rest of the track (0.9); in the mud
# the car slides wide and hits the outside barrier (9.9 s, 62 m past the line, 1.8 m right of the
# centreline, at 3.8 m/s): the run ends `crashed`. (With the planning model substepped at every
# speed it spun to a stop at the outside edge instead, 118 deg off the driving direction, and the
# recovery could not turn it round: `stalled` at 21.1 s.) Expected to pass once the controller
# adapts to the surface.
extends: ../mud-patch.yaml
description: Deep mud (friction 0.45) from 45 to 65 m past the start line.
faults:
  - kind: mud
    friction: 0.45
    from_m: 45.0
    to_m: 65.0
