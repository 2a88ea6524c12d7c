name: oval
description: >-
  The AutoRally simulator oval: about 27 x 16.5 m outside, 3 m wide, about 69 m of centreline. For quick tests.
nominal_direction: counter_clockwise
width: 3.0
friction: 0.9
map_px_per_m: 10
barrier:
  height: 0.5
  offset: 0.35
  thickness: 0.2
start:
  s: 8.0
terrain:
  amplitude: 0.02
  wavelength: 6.0
  seed: 5
# Control points [x, y] or [x, y, width], metres, in the forward (counter-clockwise) order.
centreline:
  - [0, 0]
  - [2.36, 0]
  - [4.71, 0]
  - [7.07, 0]
  - [9.43, 0]
  - [11.79, 0]
  - [14.14, 0]
  - [16.5, 0]
  - [18.5, 0.54]
  - [19.96, 2]
  - [20.5, 4]
  - [20.5, 6.75]
  - [20.5, 9.5]
  - [19.96, 11.5]
  - [18.5, 12.96]
  - [16.5, 13.5]
  - [14.14, 13.5]
  - [11.79, 13.5]
  - [9.43, 13.5]
  - [7.07, 13.5]
  - [4.71, 13.5]
  - [2.36, 13.5]
  - [0, 13.5]
  - [-2, 12.96]
  - [-3.46, 11.5]
  - [-4, 9.5]
  - [-4, 6.75]
  - [-4, 4]
  - [-3.46, 2]
  - [-2, 0.54]
