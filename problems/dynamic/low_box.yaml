# Tests the sonar ring: the open room of box_dropped.yaml, and as the robot sets off a low box (0.35 m high, 0.12 m deep, 0.6 m wide) is put down across its route, its near face 0.93 m ahead of the base's centre (0.35 m ahead of the front sonars). The Kinect (0.9 m high, pitched 20 deg down) cannot see it there: its top is under the lower edge of the field of view and nearer than the Kinect's minimum range, and stays so as the robot comes closer. The front sonars hear it (the 30 deg beam reaches down to 0.35 m from 0.29 m ahead on); the base must stop or drive round it.
name: low_box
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
    - {at: 0.05, add: {name: low_box, type: box, size: [0.12, 0.6, 0.35], pose: [2.49, 1.5, 0.175, 1, 0, 0, 0]}}
options:
  seed: 0
