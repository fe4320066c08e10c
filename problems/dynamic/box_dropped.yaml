# Tests replanning: the open room of open_room.yaml, and 0.5 s after the start a box is put down on the base route; the robot sees it with its own Kinect, stops along its path and drives around it.
name: box_dropped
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
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
    - {at: 0.5, add: {name: dropped_box, type: box, size: [0.5, 0.5, 0.6], pose: [3.2, 2.05, 0.3, 1, 0, 0, 0]}}
options:
  seed: 0
