# Generated dynamic problem (seed 1, index 8): room bench_s1_802; at t = 2.8 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (5.2 s).
name: dyn_1_008
robot: robuter_ulm
start:
  base: [2.597, 3.607, -2.125]
  arm: home
goal:
  end_effector:
    position: [6.736, 3.019, 0.879]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.5, 5.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 4.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [0.05, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [9.45, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.287, 0.762, 0.726]
    pose: [6.638, 3.166, 0.363, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.408, 0.06, 1.731]
    pose: [3.408, 0.314, 0.866, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.408, 0.06, 1.731]
    pose: [4.336, 0.314, 0.866, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.06, 0.988, 1.731]
    pose: [3.872, 0.14, 0.866, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.408, 0.988, 0.06]
    pose: [3.872, 0.314, 0.03, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.408, 0.988, 0.06]
    pose: [3.872, 0.314, 0.778, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.408, 0.988, 0.06]
    pose: [3.872, 0.314, 1.238, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.408, 0.988, 0.06]
    pose: [3.872, 0.314, 1.701, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.408, 0.988, 0.06]
    pose: [3.872, 0.314, 0.429, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.185
    height: 2.0
    pose: [3.936, 1.114, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.543, 0.551, 1.548]
    pose: [2.945, 0.798, 0.774, 0.9030698, 0.0, 0.0, 0.4294937]
  sensing:
    mode: kinect
    views:
    - [2.597, 3.607, -0.141]
    - [4.281, 2.215, 0.316]
    rate: 5.0
  unknown: free
  events:
  - at: 2.8
    add:
      name: dropped_box
      type: box
      size: [0.438, 0.377, 0.761]
      pose: [4.7074, 3.9695, 0.3805, 0.3072, 0.0, 0.0, -0.9516]
options: {seed: 802}
