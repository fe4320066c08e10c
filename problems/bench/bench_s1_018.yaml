# wbmp bench generate --seed 1, index 18: 9 x 7.5 m room, shelf 0.92 m wide, compartment 0.81-1.21 m, target 0.15 m deep; clutter: 1 table, 1 pillar, 1 box, 0 shelves; sensing kinect with 3 views.
# Reserved free: approach area 1.4 x 1.1 m centred at (3.77, 1.03), corridor 1.2 m wide from the start.
name: bench_s1_018
robot: robuter_ulm
start:
  base: [7.322, 3.567, -3.141]
  arm: home
goal:
  end_effector:
    position: [3.767, 0.312, 1.009]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.0, 7.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.0, 0.1, 2.0]
    pose: [4.5, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.0, 0.1, 2.0]
    pose: [4.5, 7.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.5, 2.0]
    pose: [0.05, 3.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.5, 2.0]
    pose: [8.95, 3.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.351, 0.06, 1.807]
    pose: [3.312, 0.286, 0.903, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.351, 0.06, 1.807]
    pose: [4.176, 0.286, 0.903, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.06, 0.925, 1.807]
    pose: [3.744, 0.14, 0.903, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.351, 0.925, 0.06]
    pose: [3.744, 0.286, 0.03, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.351, 0.925, 0.06]
    pose: [3.744, 0.286, 0.779, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.351, 0.925, 0.06]
    pose: [3.744, 0.286, 1.239, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.351, 0.925, 0.06]
    pose: [3.744, 0.286, 1.777, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.351, 0.925, 0.06]
    pose: [3.744, 0.286, 0.429, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.029, 0.696, 0.746]
    pose: [7.527, 5.313, 0.373, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.162
    height: 2.0
    pose: [4.109, 4.461, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.937, 0.421, 1.758]
    pose: [0.673, 1.174, 0.879, 0.9943819, 0.0, 0.0, 0.1058519]
  sensing:
    mode: kinect
    views:
    - [7.322, 3.567, -2.4]
    - [5.454, 2.235, -2.291]
    - [5.032, 1.934, -2.233]
  unknown: free
options: {seed: 18}
