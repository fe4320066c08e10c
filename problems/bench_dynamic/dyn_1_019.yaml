# Generated dynamic problem (seed 1, index 19): room bench_s1_1901; at t = 3.5 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (2.0 s).
name: dyn_1_019
robot: robuter_ulm
start:
  base: [1.005, 1.935, -2.24]
  arm: home
goal:
  end_effector:
    position: [6.687, 1.459, 0.914]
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
    size: [1.233, 0.804, 0.731]
    pose: [7.047, 1.357, 0.366, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.428, 0.06, 1.874]
    pose: [8.176, 2.433, 0.937, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.428, 0.06, 1.874]
    pose: [8.176, 3.514, 0.937, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.06, 1.14, 1.874]
    pose: [8.36, 2.973, 0.937, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.428, 1.14, 0.06]
    pose: [8.176, 2.973, 0.03, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.428, 1.14, 0.06]
    pose: [8.176, 2.973, 0.732, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.428, 1.14, 0.06]
    pose: [8.176, 2.973, 1.192, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.428, 1.14, 0.06]
    pose: [8.176, 2.973, 1.844, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.428, 1.14, 0.06]
    pose: [8.176, 2.973, 0.406, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [1.362, 0.658, 0.746]
    pose: [6.645, 5.007, 0.373, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.902, 0.451, 1.257]
    pose: [0.569, 4.944, 0.629, 0.9231073, 0.0, 0.0, 0.3845425]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 3.5
    add:
      name: dropped_box
      type: box
      size: [0.33, 0.391, 0.769]
      pose: [4.0095, 1.3766, 0.3847, 0.4058, 0.0, 0.0, -0.914]
options: {seed: 1901}
