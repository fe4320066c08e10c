# wbmp bench generate --seed 1, index 10: 10 x 6 m room, table 1.16 x 0.64 x 0.74 m, target 0.16 m inside its edge, tool orientation; clutter: 2 tables, 2 pillars, 3 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (2.86, 4.95), corridor 1.2 m wide from the start.
name: bench_s1_010
robot: robuter_ulm
start:
  base: [4.126, 1.376, 2.573]
  arm: home
goal:
  end_effector:
    position: [3.591, 4.951, 0.924]
    orientation: [0.0, 0.9027007, 0.0, 0.4302691]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [10.0, 6.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 5.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.0, 2.0]
    pose: [0.05, 3.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.0, 2.0]
    pose: [9.95, 3.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.158, 0.641, 0.744]
    pose: [3.75, 4.773, 0.372, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.205, 0.792, 0.724]
    pose: [6.704, 4.825, 0.362, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.472, 0.768, 0.724]
    pose: [6.102, 2.641, 0.362, 0.5080422, 0.0, 0.0, 0.8613322]
  - type: cylinder
    radius: 0.285
    height: 2.0
    pose: [1.387, 2.152, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.148
    height: 2.0
    pose: [9.236, 3.246, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.671, 0.498, 0.872]
    pose: [5.386, 0.851, 0.436, 0.0138061, 0.0, 0.0, 0.9999047]
  - type: box
    size: [0.563, 0.462, 1.642]
    pose: [4.108, 3.098, 0.821, 0.9969651, 0.0, 0.0, 0.0778499]
  - type: box
    size: [0.678, 0.544, 1.088]
    pose: [8.301, 1.879, 0.544, 0.4295872, 0.0, 0.0, 0.9030254]
  sensing: {mode: exact}
  unknown: free
options: {seed: 10}
