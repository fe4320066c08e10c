# Generated dynamic problem (seed 1, index 25): room bench_s1_2501; at t = 3.67 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (11.6 s).
name: dyn_1_025
robot: robuter_ulm
start:
  base: [7.186, 3.095, 1.502]
  arm: home
goal:
  end_effector:
    position: [1.067, 4.714, 0.904]
    orientation: [0.3421784, -0.6188004, -0.6188004, -0.3421784]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.5, 6.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.5, 0.1, 2.0]
    pose: [4.25, 6.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [0.05, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [8.45, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.156, 0.72, 0.741]
    pose: [1.136, 5.165, 0.37, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.544, 0.601, 0.743]
    pose: [3.947, 5.148, 0.372, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.069, 0.741, 0.739]
    pose: [2.562, 5.378, 0.369, 0.8089013, 0.0, 0.0, 0.5879444]
  - type: cylinder
    radius: 0.203
    height: 2.0
    pose: [6.159, 1.383, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.134
    height: 2.0
    pose: [2.507, 4.557, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.953, 0.537, 0.51]
    pose: [5.36, 1.372, 0.255, 0.5004044, 0.0, 0.0, 0.8657918]
  - type: box
    size: [0.977, 0.535, 0.722]
    pose: [1.144, 1.481, 0.361, 0.9915173, 0.0, 0.0, 0.1299747]
  - type: box
    size: [0.953, 0.499, 1.399]
    pose: [5.716, 5.095, 0.699, 0.3465188, 0.0, 0.0, 0.938043]
  sensing:
    mode: kinect
    views:
    - [7.186, 3.095, 2.883]
    - [3.037, 3.095, 2.454]
    - [1.897, 3.095, 2.044]
    rate: 5.0
  unknown: free
  events:
  - at: 3.67
    add:
      name: dropped_box
      type: box
      size: [0.355, 0.345, 0.591]
      pose: [3.1485, 3.6914, 0.2953, 0.6117, 0.0, 0.0, 0.7911]
options: {seed: 2501}
