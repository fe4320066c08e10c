# Tests world.unknown: observe: the only Kinect frame looked away from a low table behind and to the left of the start, so the view of the target region is a turn in place before the arm unfolds.
# A 5 x 3 m room; the table (top at 0.5 m) stands 1 m behind-left of the start, which faces +x (the east wall);
# the target is 0.2 m above the table top, 0.2 m in from its near edge. With `unknown: free` the arm reaches into
# space no sensor has seen.
name: observe_low_table
robot: robuter_ulm
start:
  base: [3.4, 1.0, 0.0]
  arm: home
goal:
  end_effector:
    position: [2.5, 1.9, 0.7]
world:
  bounds: [[0, 0, 0], [5, 3, 2]]
  resolution: 0.05
  obstacles:
    # walls
    - {type: box, size: [5.0, 0.1, 2.0], pose: [2.5, 0.05, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [5.0, 0.1, 2.0], pose: [2.5, 2.95, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 3.0, 2.0], pose: [0.05, 1.5, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 3.0, 2.0], pose: [4.95, 1.5, 1.0, 1, 0, 0, 0]}
    # the low table, y in [1.7, 2.5], top at 0.5 m
    - {type: box, size: [1.0, 0.8, 0.5], pose: [2.5, 2.1, 0.25, 1, 0, 0, 0]}
  sensing:
    mode: kinect
    views: [[3.4, 1.0, 0.0]]
  unknown: observe
options:
  seed: 0
