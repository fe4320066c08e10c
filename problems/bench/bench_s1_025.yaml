# wbmp bench generate --seed 1, index 25: 9.5 x 8 m room, table 1.22 x 0.61 x 0.73 m, target 0.29 m inside its edge; clutter: 1 table, 0 pillars, 1 box, 1 shelf; sensing kinect with 3 views.
# Reserved free: approach area 1.4 x 1.1 m centred at (5.96, 5.59), corridor 1.2 m wide from the start.
name: bench_s1_025
robot: robuter_ulm
start:
  base: [1.204, 3.649, 2.984]
  arm: home
goal:
  end_effector:
    position: [6.821, 5.593, 0.901]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.5, 8.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 7.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [0.05, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [9.45, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.224, 0.608, 0.728]
    pose: [7.147, 5.661, 0.364, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.437, 0.06, 1.722]
    pose: [9.172, 5.613, 0.861, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.437, 0.06, 1.722]
    pose: [9.172, 6.746, 0.861, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.06, 1.193, 1.722]
    pose: [9.36, 6.179, 0.861, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.437, 1.193, 0.06]
    pose: [9.172, 6.179, 0.03, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.437, 1.193, 0.06]
    pose: [9.172, 6.179, 0.729, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.437, 1.193, 0.06]
    pose: [9.172, 6.179, 1.189, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.437, 1.193, 0.06]
    pose: [9.172, 6.179, 1.692, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.437, 1.193, 0.06]
    pose: [9.172, 6.179, 0.404, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [1.579, 0.734, 0.736]
    pose: [4.656, 2.314, 0.368, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.944, 0.566, 1.346]
    pose: [3.37, 6.92, 0.673, 0.9669261, 0.0, 0.0, 0.2550567]
  sensing:
    mode: kinect
    views:
    - [1.204, 3.649, 0.333]
    - [4.271, 5.593, 0.0]
    - [4.755, 5.593, 0.0]
  unknown: free
options: {seed: 25}
