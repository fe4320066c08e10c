# Generated dynamic problem (seed 1, index 11): room bench_s1_1101; at t = 2.74 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (12.4 s).
name: dyn_1_011
robot: robuter_ulm
start:
  base: [6.361, 2.631, -2.038]
  arm: home
goal:
  end_effector:
    position: [3.563, 5.56, 0.908]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.0, 7.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.0, 0.1, 2.0]
    pose: [4.5, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.0, 0.1, 2.0]
    pose: [4.5, 7.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.5, 2.0]
    pose: [0.05, 3.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.5, 2.0]
    pose: [8.95, 3.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.049, 0.636, 0.731]
    pose: [3.672, 5.334, 0.365, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.182, 0.763, 0.734]
    pose: [3.56, 2.606, 0.367, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.571, 0.694, 0.726]
    pose: [1.612, 4.429, 0.363, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.238, 0.664, 0.723]
    pose: [2.43, 6.375, 0.362, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.15
    height: 2.0
    pose: [7.881, 6.998, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.474, 0.511, 1.316]
    pose: [4.473, 1.962, 0.658, 0.0680783, 0.0, 0.0, 0.99768]
  sensing:
    mode: kinect
    views:
    - [6.361, 2.631, 2.333]
    - [5.982, 6.428, -2.797]
    rate: 5.0
  unknown: free
  events:
  - at: 2.74
    add:
      name: dropped_box
      type: box
      size: [0.383, 0.392, 0.531]
      pose: [5.3365, 4.4901, 0.2656, 0.9288, 0.0, 0.0, 0.3706]
options: {seed: 1101}
