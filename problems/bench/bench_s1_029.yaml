# wbmp bench generate --seed 1, index 29: 6 x 5 m room, table 1.03 x 0.83 x 0.73 m, target 0.12 m inside its edge, tool orientation; clutter: 1 table, 1 pillar, 1 box, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (3.96, 2.11), corridor 1.2 m wide from the start.
name: bench_s1_029
robot: robuter_ulm
start:
  base: [1.196, 1.781, 2.484]
  arm: home
goal:
  end_effector:
    position: [3.96, 2.808, 0.886]
    orientation: [0.3974347, -0.5848467, -0.5848467, -0.3974347]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [6.0, 5.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [6.0, 0.1, 2.0]
    pose: [3.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [6.0, 0.1, 2.0]
    pose: [3.0, 4.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [0.05, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [5.95, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.033, 0.83, 0.735]
    pose: [3.877, 3.201, 0.367, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.469, 0.896, 0.725]
    pose: [1.508, 3.543, 0.363, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.18
    height: 2.0
    pose: [2.782, 3.709, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.762, 0.403, 0.484]
    pose: [5.222, 2.411, 0.242, 0.1420935, 0.0, 0.0, 0.9898532]
  sensing: {mode: exact}
  unknown: free
options: {seed: 29}
