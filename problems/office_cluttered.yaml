# Tests planning through clutter: a 10 x 8 m office with 4 desks, chairs, a cabinet and a pillar on the straight line to a far desk (exact sensing).
name: office_cluttered
robot: robuter_ulm
start:
  base: [1.2, 1.2, 0.0]
  arm: home
goal:
  end_effector:
    # 0.2 m in from the front edge (y = 6.55) of desk D, 0.15 m above its top
    position: [8.4, 6.75, 0.9]
world:
  bounds: [[0, 0, 0], [10, 8, 2]]
  resolution: 0.05
  obstacles:
    # walls
    - {type: box, size: [10.0, 0.1, 2.0], pose: [5.0, 0.05, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [10.0, 0.1, 2.0], pose: [5.0, 7.95, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 8.0, 2.0], pose: [0.05, 4.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 8.0, 2.0], pose: [9.95, 4.0, 1.0, 1, 0, 0, 0]}
    # desk A and its chair
    - {type: box, size: [1.4, 0.7, 0.75], pose: [3.2, 2.6, 0.375, 1, 0, 0, 0]}
    - {type: box, size: [0.45, 0.45, 0.45], pose: [3.2, 2.0, 0.225, 1, 0, 0, 0]}
    # desk B and its chair
    - {type: box, size: [1.4, 0.7, 0.75], pose: [2.2, 6.2, 0.375, 1, 0, 0, 0]}
    - {type: box, size: [0.45, 0.45, 0.45], pose: [2.2, 5.6, 0.225, 1, 0, 0, 0]}
    # desk C (rotated 90 deg) and its chair
    - {type: box, size: [1.4, 0.7, 0.75], pose: [6.6, 2.4, 0.375, 0.7071068, 0, 0, 0.7071068]}
    - {type: box, size: [0.45, 0.45, 0.45], pose: [6.0, 2.4, 0.225, 1, 0, 0, 0]}
    # desk D (the goal desk) against the far wall
    - {type: box, size: [1.4, 0.7, 0.75], pose: [8.4, 6.9, 0.375, 1, 0, 0, 0]}
    # cabinet
    - {type: box, size: [0.5, 1.2, 1.8], pose: [9.6, 1.4, 0.9, 1, 0, 0, 0]}
    # pillar on the straight start-goal line
    - {type: cylinder, radius: 0.25, height: 2.0, pose: [5.0, 4.0, 1.0, 1, 0, 0, 0]}
    # chair next to the pillar
    - {type: box, size: [0.45, 0.45, 0.45], pose: [6.4, 5.2, 0.225, 1, 0, 0, 0]}
  sensing: {mode: exact}
  unknown: free
options:
  seed: 0
