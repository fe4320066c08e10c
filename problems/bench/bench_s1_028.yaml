# wbmp bench generate --seed 1, index 28: 10 x 6.5 m room, table 1.24 x 0.71 x 0.72 m, target 0.11 m inside its edge; clutter: 1 table, 1 pillar, 2 boxes, 1 shelf; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (3.99, 3.79), corridor 1.2 m wide from the start.
name: bench_s1_028
robot: robuter_ulm
start:
  base: [8.877, 5.271, -0.992]
  arm: home
goal:
  end_effector:
    position: [3.312, 3.791, 0.87]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [10.0, 6.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 6.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [0.05, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [9.95, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.245, 0.711, 0.722]
    pose: [2.798, 3.719, 0.361, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.439, 0.06, 1.754]
    pose: [9.671, 0.952, 0.877, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.439, 0.06, 1.754]
    pose: [9.671, 1.794, 0.877, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.06, 0.902, 1.754]
    pose: [9.86, 1.373, 0.877, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.439, 0.902, 0.06]
    pose: [9.671, 1.373, 0.03, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.439, 0.902, 0.06]
    pose: [9.671, 1.373, 0.773, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.439, 0.902, 0.06]
    pose: [9.671, 1.373, 1.233, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.439, 0.902, 0.06]
    pose: [9.671, 1.373, 1.724, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.439, 0.902, 0.06]
    pose: [9.671, 1.373, 0.426, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [1.139, 0.614, 0.726]
    pose: [6.328, 5.111, 0.363, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.276
    height: 2.0
    pose: [0.721, 1.018, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.975, 0.517, 1.765]
    pose: [2.7, 1.496, 0.882, 0.8593613, 0.0, 0.0, 0.511369]
  - type: box
    size: [0.587, 0.555, 1.413]
    pose: [7.683, 2.519, 0.707, 0.946096, 0.0, 0.0, 0.3238863]
  sensing: {mode: exact}
  unknown: free
options: {seed: 28}
