# Tests the basic reach in an open 8 x 6 m room: drive across the room and reach 0.15 m over one table (exact sensing).
name: open_room
robot: robuter_ulm
start:
  base: [1.5, 1.5, 0.0]
  arm: home
goal:
  end_effector:
    position: [5.15, 3.0, 0.9]
world:
  bounds: [[0, 0, 0], [8, 6, 2]]
  resolution: 0.05
  obstacles:
    # walls: 0.1 m thick, 2 m high, inside the bounds
    - {type: box, size: [8.0, 0.1, 2.0], pose: [4.0, 0.05, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [8.0, 0.1, 2.0], pose: [4.0, 5.95, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [0.05, 3.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [7.95, 3.0, 1.0, 1, 0, 0, 0]}
    # table 1.2 x 0.8 x 0.75 m, near edge at x = 5.0
    - {type: box, size: [1.2, 0.8, 0.75], pose: [5.6, 3.0, 0.375, 1, 0, 0, 0]}
  sensing: {mode: exact}
  unknown: free
options:
  seed: 0
