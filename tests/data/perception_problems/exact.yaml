name: perception_exact
robot: robuter_ulm
start: {base: [1.0, 3.0, 0.0], arm: home}
goal: {base: [6.5, 3.0, 0.0]}
world:
  bounds: [[0, 0, 0], [8, 6, 2]]
  resolution: 0.05
  obstacles:
    - {type: box, size: [0.8, 1.2, 0.75], pose: [3.5, 3.0, 0.375, 1, 0, 0, 0]}
    - {type: cylinder, radius: 0.2, height: 1.8, pose: [3.0, 1.5, 0.9, 1, 0, 0, 0]}
    - {type: sphere, radius: 0.3, pose: [4.0, 4.2, 1.0, 1, 0, 0, 0]}
  sensing:
    mode: exact
    views: [[1.0, 3.0, 0.0], [1.0, 3.0, 0.5], [1.0, 3.0, -0.5]]
  unknown: occupied
