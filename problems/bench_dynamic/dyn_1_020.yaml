# Generated dynamic problem (seed 1, index 20): room bench_s1_2003; at t = 0.65 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (4.5 s).
name: dyn_1_020
robot: robuter_ulm
start:
  base: [5.863, 3.868, -2.302]
  arm: home
goal:
  end_effector:
    position: [3.554, 0.337, 1.092]
    orientation: [0.5, 0.5, 0.5, -0.5]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [10.0, 6.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 5.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.0, 2.0]
    pose: [0.05, 3.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.0, 2.0]
    pose: [9.95, 3.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.361, 0.06, 1.692]
    pose: [3.187, 0.291, 0.846, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.361, 0.06, 1.692]
    pose: [4.04, 0.291, 0.846, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.06, 0.913, 1.692]
    pose: [3.613, 0.14, 0.846, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.361, 0.913, 0.06]
    pose: [3.613, 0.291, 0.03, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.361, 0.913, 0.06]
    pose: [3.613, 0.291, 0.862, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.361, 0.913, 0.06]
    pose: [3.613, 0.291, 1.322, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.361, 0.913, 0.06]
    pose: [3.613, 0.291, 1.662, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.361, 0.913, 0.06]
    pose: [3.613, 0.291, 0.471, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.478, 0.663, 0.724]
    pose: [8.122, 2.712, 0.362, 0.4105808, 0.0, 0.0, 0.9118242]
  - type: box
    size: [1.282, 0.602, 0.739]
    pose: [1.952, 3.342, 0.369, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.3
    height: 2.0
    pose: [8.0, 0.578, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.998, 0.475, 1.787]
    pose: [0.935, 1.429, 0.893, 0.7900368, 0.0, 0.0, 0.6130595]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 0.65
    add:
      name: dropped_box
      type: box
      size: [0.432, 0.351, 0.407]
      pose: [4.5734, 2.0316, 0.2037, 0.1128, 0.0, 0.0, 0.9936]
options: {seed: 2003}
