# Tests planning on a map from simulated Kinect frames: an 8 x 6 m room with a table and a box seen from 3 base views; unseen space counts as free.
name: sim_kinect_room
robot: robuter_ulm
start:
  base: [1.5, 3.0, 0.0]
  arm: home
goal:
  end_effector:
    # 0.15 m in from the table's near edge (x = 4.9), 0.15 m above its top
    position: [5.05, 3.0, 0.9]
world:
  bounds: [[0, 0, 0], [8, 6, 2]]
  resolution: 0.05
  obstacles:
    # walls
    - {type: box, size: [8.0, 0.1, 2.0], pose: [4.0, 0.05, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [8.0, 0.1, 2.0], pose: [4.0, 5.95, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [0.05, 3.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [7.95, 3.0, 1.0, 1, 0, 0, 0]}
    # table (x in [4.9, 6.1]) and a box between start and table, off the straight line
    - {type: box, size: [1.2, 0.8, 0.75], pose: [5.5, 3.0, 0.375, 1, 0, 0, 0]}
    - {type: box, size: [0.5, 0.5, 0.5], pose: [3.4, 3.9, 0.25, 1, 0, 0, 0]}
  sensing:
    mode: kinect
    # base poses of the frames: from the start, and from either side of the approach
    views: [[1.5, 3.0, 0.0], [2.6, 1.6, 0.5], [2.6, 4.4, -0.5]]
  unknown: observe
options:
  seed: 0
