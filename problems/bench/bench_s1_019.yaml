# wbmp bench generate --seed 1, index 19: 6.5 x 5.5 m room, table 1.30 x 0.84 x 0.75 m, target 0.18 m inside its edge; clutter: 2 tables, 2 pillars, 3 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (4.17, 2.98), corridor 1.2 m wide from the start.
name: bench_s1_019
robot: robuter_ulm
start:
  base: [1.024, 2.899, -2.931]
  arm: home
goal:
  end_effector:
    position: [4.172, 2.223, 0.932]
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
    size: [1.295, 0.836, 0.748]
    pose: [3.901, 1.989, 0.374, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.257, 0.699, 0.741]
    pose: [4.61, 4.095, 0.371, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.199, 0.835, 0.731]
    pose: [1.283, 1.583, 0.366, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.122
    height: 2.0
    pose: [3.471, 0.609, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.186
    height: 2.0
    pose: [2.949, 0.812, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.661, 0.539, 1.489]
    pose: [1.541, 0.65, 0.745, 0.6336158, 0.0, 0.0, 0.7736478]
  - type: box
    size: [0.883, 0.543, 1.261]
    pose: [3.178, 4.231, 0.631, 0.8305918, 0.0, 0.0, 0.5568817]
  - type: box
    size: [0.611, 0.445, 1.066]
    pose: [5.841, 4.074, 0.533, 0.2695842, 0.0, 0.0, 0.9629768]
  sensing: {mode: exact}
  unknown: free
options: {seed: 19}
