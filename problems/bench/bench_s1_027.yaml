# wbmp bench generate --seed 1, index 27: 6 x 5 m room, table 1.43 x 0.77 x 0.72 m, target 0.13 m inside its edge; clutter: 1 table, 1 pillar, 3 boxes, 1 shelf; sensing kinect with 3 views.
# Reserved free: approach area 1.4 x 1.1 m centred at (3.26, 1.96), corridor 1.2 m wide from the start.
name: bench_s1_027
robot: robuter_ulm
start:
  base: [1.02, 4.006, -0.83]
  arm: home
goal:
  end_effector:
    position: [3.96, 1.96, 0.909]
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
    size: [1.43, 0.767, 0.725]
    pose: [4.217, 2.387, 0.362, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.388, 0.06, 1.693]
    pose: [3.068, 0.304, 0.847, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.388, 0.06, 1.693]
    pose: [4.164, 0.304, 0.847, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.06, 1.156, 1.693]
    pose: [3.616, 0.14, 0.847, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.388, 1.156, 0.06]
    pose: [3.616, 0.304, 0.03, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.388, 1.156, 0.06]
    pose: [3.616, 0.304, 0.792, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.388, 1.156, 0.06]
    pose: [3.616, 0.304, 1.252, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.388, 1.156, 0.06]
    pose: [3.616, 0.304, 1.663, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.388, 1.156, 0.06]
    pose: [3.616, 0.304, 0.436, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.139, 0.693, 0.736]
    pose: [1.443, 1.595, 0.368, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.121
    height: 2.0
    pose: [4.977, 4.458, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.622, 0.459, 0.592]
    pose: [5.169, 2.461, 0.296, 0.6345137, 0.0, 0.0, 0.7729116]
  - type: box
    size: [0.565, 0.537, 0.895]
    pose: [0.589, 2.064, 0.447, 0.8977367, 0.0, 0.0, 0.4405325]
  - type: box
    size: [0.533, 0.599, 0.706]
    pose: [5.273, 1.259, 0.353, 0.6343489, 0.0, 0.0, 0.7730469]
  sensing:
    mode: kinect
    views:
    - [1.02, 4.006, -0.608]
    - [2.389, 4.006, -0.916]
    - [3.188, 4.006, -1.21]
  unknown: free
options: {seed: 27}
