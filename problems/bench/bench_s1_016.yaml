# wbmp bench generate --seed 1, index 16: 7.5 x 5 m room, shelf 0.91 m wide, compartment 0.72-1.12 m, target 0.12 m deep; clutter: 2 tables, 0 pillars, 1 box, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (6.41, 1.64), corridor 1.2 m wide from the start.
name: bench_s1_016
robot: robuter_ulm
start:
  base: [0.907, 2.461, -1.094]
  arm: home
goal:
  end_effector:
    position: [7.101, 1.636, 0.922]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [7.5, 5.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [7.5, 0.1, 2.0]
    pose: [3.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [7.5, 0.1, 2.0]
    pose: [3.75, 4.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [0.05, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [7.45, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.407, 0.06, 1.822]
    pose: [7.187, 1.181, 0.911, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.407, 0.06, 1.822]
    pose: [7.187, 2.036, 0.911, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.06, 0.915, 1.822]
    pose: [7.36, 1.609, 0.911, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.407, 0.915, 0.06]
    pose: [7.187, 1.609, 0.03, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.407, 0.915, 0.06]
    pose: [7.187, 1.609, 0.692, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.407, 0.915, 0.06]
    pose: [7.187, 1.609, 1.152, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.407, 0.915, 0.06]
    pose: [7.187, 1.609, 1.792, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.407, 0.915, 0.06]
    pose: [7.187, 1.609, 0.386, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [1.049, 0.771, 0.739]
    pose: [1.753, 3.75, 0.37, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.061, 0.611, 0.724]
    pose: [6.223, 3.854, 0.362, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.733, 0.463, 0.887]
    pose: [1.595, 0.548, 0.443, 0.9582764, 0.0, 0.0, 0.2858431]
  sensing: {mode: exact}
  unknown: free
options: {seed: 16}
