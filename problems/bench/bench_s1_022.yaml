# wbmp bench generate --seed 1, index 22: 6.5 x 6 m room, shelf 0.99 m wide, compartment 0.73-1.13 m, target 0.13 m deep; clutter: 3 tables, 1 pillar, 3 boxes, 0 shelves; sensing kinect with 3 views.
# Reserved free: approach area 1.4 x 1.1 m centred at (1.09, 1.60), corridor 1.2 m wide from the start.
name: bench_s1_022
robot: robuter_ulm
start:
  base: [3.961, 2.304, -0.711]
  arm: home
goal:
  end_effector:
    position: [0.39, 1.605, 0.933]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [6.5, 6.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [6.5, 0.1, 2.0]
    pose: [3.25, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [6.5, 0.1, 2.0]
    pose: [3.25, 5.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.0, 2.0]
    pose: [0.05, 3.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.0, 2.0]
    pose: [6.45, 3.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.411, 0.06, 1.729]
    pose: [0.315, 2.18, 0.864, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.411, 0.06, 1.729]
    pose: [0.315, 1.251, 0.864, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.06, 0.989, 1.729]
    pose: [0.14, 1.716, 0.864, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.411, 0.989, 0.06]
    pose: [0.315, 1.716, 0.03, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.411, 0.989, 0.06]
    pose: [0.315, 1.716, 0.703, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.411, 0.989, 0.06]
    pose: [0.315, 1.716, 1.163, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.411, 0.989, 0.06]
    pose: [0.315, 1.716, 1.699, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.411, 0.989, 0.06]
    pose: [0.315, 1.716, 0.391, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.038, 0.623, 0.723]
    pose: [1.385, 4.796, 0.361, 0.8877676, 0.0, 0.0, 0.4602919]
  - type: box
    size: [1.305, 0.638, 0.73]
    pose: [1.855, 3.795, 0.365, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.067, 0.692, 0.745]
    pose: [4.968, 4.442, 0.373, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.225
    height: 2.0
    pose: [2.74, 0.512, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.718, 0.436, 0.703]
    pose: [4.025, 5.395, 0.351, 0.6314938, 0.0, 0.0, 0.775381]
  - type: box
    size: [0.683, 0.435, 0.596]
    pose: [3.004, 4.028, 0.298, 0.431012, 0.0, 0.0, 0.9023462]
  - type: box
    size: [0.47, 0.418, 0.662]
    pose: [1.966, 3.081, 0.331, 0.7534568, 0.0, 0.0, 0.6574974]
  sensing:
    mode: kinect
    views:
    - [3.961, 2.304, -2.948]
    - [2.988, 1.605, 3.142]
    - [2.501, 1.605, 3.142]
  unknown: free
options: {seed: 22}
