# wbmp bench generate --seed 1, index 12: 8.5 x 5.5 m room, table 1.36 x 0.69 x 0.74 m, target 0.28 m inside its edge; clutter: 2 tables, 2 pillars, 3 boxes, 0 shelves; sensing kinect with 3 views.
# Reserved free: approach area 1.4 x 1.1 m centred at (1.50, 2.79), corridor 1.2 m wide from the start.
name: bench_s1_012
robot: robuter_ulm
start:
  base: [7.21, 1.823, -2.152]
  arm: home
goal:
  end_effector:
    position: [1.496, 1.941, 0.923]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.5, 5.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 5.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [0.05, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [8.45, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.361, 0.686, 0.738]
    pose: [1.366, 1.538, 0.369, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.131, 0.79, 0.73]
    pose: [2.556, 4.114, 0.365, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.218, 0.782, 0.729]
    pose: [3.648, 1.376, 0.365, 0.9681366, 0.0, 0.0, 0.2504227]
  - type: cylinder
    radius: 0.156
    height: 2.0
    pose: [1.218, 4.308, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.259
    height: 2.0
    pose: [7.364, 4.361, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.464, 0.403, 1.344]
    pose: [6.507, 4.506, 0.672, 0.337928, 0.0, 0.0, 0.941172]
  - type: box
    size: [0.574, 0.588, 0.995]
    pose: [4.981, 0.561, 0.497, 0.2846946, 0.0, 0.0, 0.9586183]
  - type: box
    size: [0.875, 0.463, 0.78]
    pose: [6.961, 3.778, 0.39, 0.9999451, 0.0, 0.0, 0.0104786]
  sensing:
    mode: kinect
    views:
    - [7.21, 1.823, 3.121]
    - [3.917, 2.789, -2.805]
    - [3.433, 2.789, -2.729]
  unknown: free
options: {seed: 12}
