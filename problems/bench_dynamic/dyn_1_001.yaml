# Generated dynamic problem (seed 1, index 1): room bench_s1_100; at t = 0.68 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (5.7 s).
name: dyn_1_001
robot: robuter_ulm
start:
  base: [3.126, 5.865, -1.773]
  arm: home
goal:
  end_effector:
    position: [2.528, 1.804, 0.916]
    orientation: [0.5265703, 0.0, -0.8501316, 0.0]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [7.0, 7.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [7.0, 0.1, 2.0]
    pose: [3.5, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [7.0, 0.1, 2.0]
    pose: [3.5, 6.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.0, 2.0]
    pose: [0.05, 3.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.0, 2.0]
    pose: [6.95, 3.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.596, 0.749, 0.744]
    pose: [1.913, 1.648, 0.372, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.396, 0.06, 1.778]
    pose: [1.455, 6.692, 0.889, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.396, 0.06, 1.778]
    pose: [0.533, 6.692, 0.889, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.06, 0.982, 1.778]
    pose: [0.994, 6.86, 0.889, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.396, 0.982, 0.06]
    pose: [0.994, 6.692, 0.03, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.396, 0.982, 0.06]
    pose: [0.994, 6.692, 0.727, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.396, 0.982, 0.06]
    pose: [0.994, 6.692, 1.187, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.396, 0.982, 0.06]
    pose: [0.994, 6.692, 1.748, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.396, 0.982, 0.06]
    pose: [0.994, 6.692, 0.403, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [1.594, 0.623, 0.738]
    pose: [1.59, 3.927, 0.369, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.438, 0.67, 0.729]
    pose: [5.153, 3.003, 0.364, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.603, 0.42, 0.986]
    pose: [5.998, 4.197, 0.493, 0.8749958, 0.0, 0.0, 0.4841305]
  - type: box
    size: [0.941, 0.53, 0.59]
    pose: [5.18, 1.309, 0.295, 0.9276478, 0.0, 0.0, 0.3734562]
  sensing:
    mode: kinect
    views:
    - [3.126, 5.865, -1.717]
    - [3.281, 4.282, -1.866]
    rate: 5.0
  unknown: free
  events:
  - at: 0.68
    add:
      name: dropped_box
      type: box
      size: [0.423, 0.351, 0.796]
      pose: [3.2212, 3.6014, 0.3979, 0.1393, 0.0, 0.0, -0.9903]
options: {seed: 100}
