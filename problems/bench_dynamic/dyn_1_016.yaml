# Generated dynamic problem (seed 1, index 16): room bench_s1_1600; at t = 0.84 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (6.5 s).
name: dyn_1_016
robot: robuter_ulm
start:
  base: [7.403, 3.839, -2.269]
  arm: home
goal:
  end_effector:
    position: [4.572, 2.471, 0.892]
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
    size: [1.585, 0.684, 0.727]
    pose: [4.668, 2.308, 0.364, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.555, 0.652, 0.747]
    pose: [6.979, 2.418, 0.373, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.006, 0.704, 0.737]
    pose: [2.349, 1.141, 0.368, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.833, 0.546, 1.758]
    pose: [1.441, 3.913, 0.879, 0.6478327, 0.0, 0.0, 0.7617826]
  - type: box
    size: [0.871, 0.424, 1.712]
    pose: [5.742, 0.596, 0.856, 0.9573489, 0.0, 0.0, 0.2889344]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 0.84
    add:
      name: dropped_box
      type: box
      size: [0.474, 0.345, 0.53]
      pose: [5.2814, 3.8722, 0.265, 0.9986, 0.0, 0.0, -0.0533]
options: {seed: 1600}
