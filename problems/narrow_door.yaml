# Tests a narrow passage: two rooms joined by a 1.0 m door; the base starts facing away from it and must turn and pass through to a table in the other room (exact sensing).
name: narrow_door
robot: robuter_ulm
start:
  base: [2.5, 3.0, 3.14159265]
  arm: home
goal:
  end_effector:
    # 0.15 m in from the table's near edge (x = 8.1), 0.15 m above its top
    position: [8.25, 3.0, 0.9]
world:
  bounds: [[0, 0, 0], [10, 6, 2]]
  resolution: 0.05
  obstacles:
    # outer walls
    - {type: box, size: [10.0, 0.1, 2.0], pose: [5.0, 0.05, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [10.0, 0.1, 2.0], pose: [5.0, 5.95, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [0.05, 3.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [9.95, 3.0, 1.0, 1, 0, 0, 0]}
    # dividing wall at x = 5 with a door y in [2.5, 3.5] (1.0 m)
    - {type: box, size: [0.1, 2.5, 2.0], pose: [5.0, 1.25, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 2.5, 2.0], pose: [5.0, 4.75, 1.0, 1, 0, 0, 0]}
    # table in the right room
    - {type: box, size: [0.8, 1.2, 0.75], pose: [8.5, 3.0, 0.375, 1, 0, 0, 0]}
  sensing: {mode: exact}
  unknown: free
options:
  seed: 0
