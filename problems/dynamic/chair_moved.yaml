# Tests replanning near the goal: the open room of open_room.yaml; 1 s after the start a chair is moved next to the table, into the arm's path to the target; the robot reaches from another side.
name: chair_moved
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
    - {type: box, size: [8.0, 0.1, 2.0], pose: [4.0, 0.05, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [8.0, 0.1, 2.0], pose: [4.0, 5.95, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [0.05, 3.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [7.95, 3.0, 1.0, 1, 0, 0, 0]}
    - {name: table, type: box, size: [1.2, 0.8, 0.75], pose: [5.6, 3.0, 0.375, 1, 0, 0, 0]}
    - {name: chair, type: box, size: [0.45, 0.45, 1.0], pose: [6.8, 1.0, 0.5, 1, 0, 0, 0]}
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
    - {at: 1.0, move: {name: chair, pose: [4.75, 2.3, 0.5, 1, 0, 0, 0]}}
options:
  seed: 0
