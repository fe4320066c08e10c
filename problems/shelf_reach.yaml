# Tests an oriented reach into a confined space: the tool enters a shelf compartment (0.37 m high, 0.92 m wide) horizontally (tool z along +x) at 1.0 m height (exact sensing).
name: shelf_reach
robot: robuter_ulm
start:
  base: [1.5, 3.0, 0.0]
  arm: home
goal:
  end_effector:
    # 0.12 m inside the shelf front (x = 6.5), centre of the 0.815-1.185 m compartment
    position: [6.62, 3.0, 1.0]
    orientation: [0.7071068, 0.0, 0.7071068, 0.0]   # rot_y(90 deg): tool z -> world +x
    orientation_tolerance: 0.05
world:
  bounds: [[0, 0, 0], [8, 6, 2]]
  resolution: 0.05
  obstacles:
    # walls
    - {type: box, size: [8.0, 0.1, 2.0], pose: [4.0, 0.05, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [8.0, 0.1, 2.0], pose: [4.0, 5.95, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [0.05, 3.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [7.95, 3.0, 1.0, 1, 0, 0, 0]}
    # shelf: x in [6.5, 6.9], y in [2.5, 3.5], 1.8 m high; side panels and back 0.04 m
    - {type: box, size: [0.4, 0.04, 1.8], pose: [6.7, 2.52, 0.9, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 0.04, 1.8], pose: [6.7, 3.48, 0.9, 1, 0, 0, 0]}
    - {type: box, size: [0.04, 1.0, 1.8], pose: [6.88, 3.0, 0.9, 1, 0, 0, 0]}
    # boards 0.03 m thick, tops at 0.05, 0.43, 0.815, 1.215, 1.6, 1.8 m
    - {type: box, size: [0.4, 1.0, 0.05], pose: [6.7, 3.0, 0.025, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.03], pose: [6.7, 3.0, 0.415, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.03], pose: [6.7, 3.0, 0.8, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.03], pose: [6.7, 3.0, 1.2, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.03], pose: [6.7, 3.0, 1.585, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.03], pose: [6.7, 3.0, 1.785, 1, 0, 0, 0]}
  sensing: {mode: exact}
  unknown: free
options:
  seed: 0
