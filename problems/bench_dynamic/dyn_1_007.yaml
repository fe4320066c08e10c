# Generated dynamic problem (seed 1, index 7): room bench_s1_701; at t = 2.37 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (4.7 s).
name: dyn_1_007
robot: robuter_ulm
start:
  base: [0.941, 1.935, 1.499]
  arm: home
goal:
  end_effector:
    position: [4.996, 3.674, 0.903]
    orientation: [0.5356056, 0.0, -0.8444683, 0.0]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [10.0, 5.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 5.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [0.05, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [9.95, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.021, 0.826, 0.735]
    pose: [4.847, 3.578, 0.368, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.077, 0.703, 0.737]
    pose: [7.356, 2.721, 0.369, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.136
    height: 2.0
    pose: [9.003, 2.506, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.714, 0.424, 0.541]
    pose: [8.189, 2.016, 0.27, 0.9253103, 0.0, 0.0, 0.3792109]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 2.37
    add:
      name: dropped_box
      type: box
      size: [0.382, 0.389, 0.688]
      pose: [3.9011, 2.6562, 0.3439, 0.9708, 0.0, 0.0, 0.2399]
options: {seed: 701}
