# wbmp bench generate --seed 1, index 26: 8 x 5.5 m room, shelf 1.00 m wide, compartment 0.86-1.26 m, target 0.13 m deep, tool orientation; clutter: 3 tables, 0 pillars, 2 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (6.96, 1.13), corridor 1.2 m wide from the start.
name: bench_s1_026
robot: robuter_ulm
start:
  base: [1.919, 3.882, 1.593]
  arm: home
goal:
  end_effector:
    position: [7.655, 1.126, 1.063]
    orientation: [0.7071068, 0.0, 0.7071068, 0.0]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.0, 5.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 5.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [0.05, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [7.95, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.362, 0.06, 1.691]
    pose: [7.709, 0.659, 0.845, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.362, 0.06, 1.691]
    pose: [7.709, 1.601, 0.845, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.06, 1.002, 1.691]
    pose: [7.86, 1.13, 0.845, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.362, 1.002, 0.06]
    pose: [7.709, 1.13, 0.03, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.362, 1.002, 0.06]
    pose: [7.709, 1.13, 0.833, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.362, 1.002, 0.06]
    pose: [7.709, 1.13, 1.293, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.362, 1.002, 0.06]
    pose: [7.709, 1.13, 1.661, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.362, 1.002, 0.06]
    pose: [7.709, 1.13, 0.456, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [1.226, 0.69, 0.721]
    pose: [1.476, 2.207, 0.361, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.054, 0.785, 0.732]
    pose: [3.945, 4.465, 0.366, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.497, 0.605, 0.75]
    pose: [6.566, 2.929, 0.375, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.835, 0.599, 0.52]
    pose: [4.708, 1.035, 0.26, 0.827235, 0.0, 0.0, 0.5618561]
  - type: box
    size: [0.896, 0.504, 1.532]
    pose: [4.909, 3.936, 0.766, 0.574565, 0.0, 0.0, 0.8184589]
  sensing: {mode: exact}
  unknown: free
options: {seed: 26}
