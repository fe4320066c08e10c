# Tests a goal that becomes unreachable: the two rooms of narrow_door.yaml, and 1 s after the start the door closes; the robot sees it, stops and ends with unreachable_goal, at rest and clear of the door.
name: door_closes
robot: robuter_ulm
start:
  base: [3.0, 3.0, 0.0]
  arm: home
goal:
  end_effector:
    position: [8.25, 3.0, 0.9]
world:
  bounds: [[0, 0, 0], [10, 6, 2]]
  resolution: 0.05
  obstacles:
    - {type: box, size: [10.0, 0.1, 2.0], pose: [5.0, 0.05, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [10.0, 0.1, 2.0], pose: [5.0, 5.95, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [0.05, 3.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [9.95, 3.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 2.5, 2.0], pose: [5.0, 1.25, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 2.5, 2.0], pose: [5.0, 4.75, 1.0, 1, 0, 0, 0]}
    - {name: table, type: box, size: [0.8, 1.2, 0.75], pose: [8.5, 3.0, 0.375, 1, 0, 0, 0]}
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
    - {at: 0.6, add: {name: door, type: box, size: [0.1, 1.0, 2.0], pose: [5.0, 3.0, 1.0, 1, 0, 0, 0]}}
options:
  seed: 0
