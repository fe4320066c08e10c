# Tests an oriented reach into a confined space: the tool enters a shelf compartment (0.37 m high, 0.88 m wide) horizontally (tool z along +x) at 1.0 m height (exact sensing).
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
    # shelf: x in [6.5, 6.9], y in [2.5, 3.5], 1.8 m high; side panels and back 0.06 m
    # (every part at least one 0.05 m voxel thick, so exact voxelisation keeps it)
    - {type: box, size: [0.4, 0.06, 1.8], pose: [6.7, 2.53, 0.9, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 0.06, 1.8], pose: [6.7, 3.47, 0.9, 1, 0, 0, 0]}
    - {type: box, size: [0.06, 1.0, 1.8], pose: [6.87, 3.0, 0.9, 1, 0, 0, 0]}
    # boards 0.06 m thick; the target compartment is open from 0.815 to 1.185 m
    - {type: box, size: [0.4, 1.0, 0.06], pose: [6.7, 3.0, 0.03, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.06], pose: [6.7, 3.0, 0.42, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.06], pose: [6.7, 3.0, 0.785, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.06], pose: [6.7, 3.0, 1.215, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.06], pose: [6.7, 3.0, 1.6, 1, 0, 0, 0]}
    - {type: box, size: [0.4, 1.0, 0.06], pose: [6.7, 3.0, 1.77, 1, 0, 0, 0]}
  sensing: {mode: exact}
  unknown: free
options:
  seed: 0
