# wbmp bench generate --seed 1, index 13: 6.5 x 5.5 m room, table 1.09 x 0.73 x 0.72 m, target 0.23 m inside its edge; clutter: 3 tables, 0 pillars, 2 boxes, 1 shelf; sensing kinect with 2 views.
# Reserved free: approach area 1.4 x 1.1 m centred at (2.72, 1.18), corridor 1.2 m wide from the start.
name: bench_s1_013
robot: robuter_ulm
start:
  base: [3.259, 3.817, 1.522]
  arm: home
goal:
  end_effector:
    position: [3.52, 1.182, 0.865]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [6.5, 5.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [6.5, 0.1, 2.0]
    pose: [3.25, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [6.5, 0.1, 2.0]
    pose: [3.25, 5.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [0.05, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [6.45, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.088, 0.728, 0.721]
    pose: [3.837, 1.082, 0.361, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.357, 0.06, 1.837]
    pose: [1.991, 5.212, 0.918, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.357, 0.06, 1.837]
    pose: [1.161, 5.212, 0.918, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.06, 0.89, 1.837]
    pose: [1.576, 5.36, 0.918, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.357, 0.89, 0.06]
    pose: [1.576, 5.212, 0.03, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.357, 0.89, 0.06]
    pose: [1.576, 5.212, 0.711, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.357, 0.89, 0.06]
    pose: [1.576, 5.212, 1.171, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.357, 0.89, 0.06]
    pose: [1.576, 5.212, 1.807, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.357, 0.89, 0.06]
    pose: [1.576, 5.212, 0.396, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [1.429, 0.803, 0.73]
    pose: [1.223, 1.634, 0.365, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.298, 0.777, 0.735]
    pose: [5.324, 3.645, 0.367, 0.989883, 0.0, 0.0, 0.1418858]
  - type: box
    size: [1.262, 0.604, 0.739]
    pose: [1.486, 4.0, 0.369, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.449, 0.538, 1.077]
    pose: [5.997, 1.914, 0.538, 0.0769746, 0.0, 0.0, 0.9970331]
  - type: box
    size: [0.494, 0.474, 0.754]
    pose: [5.616, 2.564, 0.377, 0.9216175, 0.0, 0.0, 0.3880995]
  sensing:
    mode: kinect
    views:
    - [3.259, 3.817, -1.472]
    - [2.723, 3.638, -1.257]
  unknown: free
options: {seed: 13}
