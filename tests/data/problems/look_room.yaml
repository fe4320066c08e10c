# Copied from the dev split (wbmp bench --fresh --seed 1 --family kinect_free, index 2) for tests/test_lookahead.py:
# without the look rule the run enters space no sensor observed.
# wbmp bench --fresh, family kinect_free (seed 1, index 2): Kinect views only where x > 2.03 m, facing away; the far side (x < 2.03 m) never seen, unknown free
# base room: wbmp bench generate --seed 1, index 4000200: 6.5 x 6 m room, table 1.44 x 0.85 x 0.74 m, target 0.25 m inside its edge; clutter: 2 tables, 2 pillars, 2 boxes, 0 shelves; sensing exact.
# Reserved free: approach area 1.4 x 1.1 m centred at (2.91, 1.66), corridor 1.2 m wide from the start.
# Witness: wbmp solves it, judged.
name: kinect_free_s1_002
robot: robuter_ulm
start:
  base: [5.084, 3.182, -0.698]
  arm: home
goal:
  end_effector:
    position: [3.731, 1.656, 0.894]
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
    size: [1.436, 0.847, 0.735]
    pose: [3.907, 1.225, 0.368, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.175, 0.704, 0.744]
    pose: [1.862, 2.788, 0.372, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.134, 0.694, 0.745]
    pose: [1.19, 1.28, 0.373, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.197
    height: 2.0
    pose: [2.475, 3.954, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.132
    height: 2.0
    pose: [5.417, 1.311, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.462, 0.528, 0.784]
    pose: [2.446, 4.682, 0.392, 0.3118768, 0.0, 0.0, 0.9501225]
  - type: box
    size: [0.988, 0.42, 1.267]
    pose: [5.856, 4.227, 0.633, 0.2501343, 0.0, 0.0, 0.9682112]
  - type: box
    size: [0.614, 0.336, 0.641]
    pose: [1.143, 2.783, 0.32, 0.7668488, 0.0, 0.0, 0.6418278]
  sensing:
    mode: kinect
    views:
    - [5.084, 3.182, -0.698]
    - [3.525, 3.182, -0.698]
  unknown: free
options: {seed: 4000200}
