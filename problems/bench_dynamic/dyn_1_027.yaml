# Generated dynamic problem (seed 1, index 27): room bench_s1_2700; at t = 2.45 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (5.7 s).
name: dyn_1_027
robot: robuter_ulm
start:
  base: [1.599, 2.769, -3.093]
  arm: home
goal:
  end_effector:
    position: [3.897, 7.6, 0.903]
    orientation: [0.5, -0.5, 0.5, 0.5]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.0, 8.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 7.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [0.05, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [7.95, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.397, 0.06, 1.885]
    pose: [4.495, 7.691, 0.942, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.397, 0.06, 1.885]
    pose: [3.527, 7.691, 0.942, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.06, 1.028, 1.885]
    pose: [4.011, 7.86, 0.942, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.397, 1.028, 0.06]
    pose: [4.011, 7.691, 0.03, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.397, 1.028, 0.06]
    pose: [4.011, 7.691, 0.673, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.397, 1.028, 0.06]
    pose: [4.011, 7.691, 1.133, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.397, 1.028, 0.06]
    pose: [4.011, 7.691, 1.855, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.397, 1.028, 0.06]
    pose: [4.011, 7.691, 0.376, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [1.41, 0.756, 0.738]
    pose: [5.543, 2.05, 0.369, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.284
    height: 2.0
    pose: [6.279, 3.874, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.222
    height: 2.0
    pose: [0.554, 0.719, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.832, 0.529, 1.755]
    pose: [4.265, 4.462, 0.877, 0.9203002, 0.0, 0.0, 0.3912129]
  - type: box
    size: [0.718, 0.492, 1.19]
    pose: [6.706, 0.791, 0.595, 0.0473056, 0.0, 0.0, 0.9988805]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 2.45
    add:
      name: dropped_box
      type: box
      size: [0.463, 0.423, 0.673]
      pose: [2.3189, 4.8827, 0.3365, 0.9877, 0.0, 0.0, -0.1563]
options: {seed: 2700}
