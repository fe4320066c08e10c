# Generated dynamic problem (seed 1, index 24): room bench_s1_2400; at t = 1.89 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (4.7 s).
name: dyn_1_024
robot: robuter_ulm
start:
  base: [5.526, 3.647, 1.407]
  arm: home
goal:
  end_effector:
    position: [1.213, 5.152, 1.096]
    orientation: [0.5, -0.5, 0.5, 0.5]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [7.0, 5.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [7.0, 0.1, 2.0]
    pose: [3.5, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [7.0, 0.1, 2.0]
    pose: [3.5, 5.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [0.05, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [6.95, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.351, 0.06, 1.605]
    pose: [1.762, 5.214, 0.803, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.351, 0.06, 1.605]
    pose: [0.681, 5.214, 0.803, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.06, 1.142, 1.605]
    pose: [1.221, 5.36, 0.803, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.351, 1.142, 0.06]
    pose: [1.221, 5.214, 0.03, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.351, 1.142, 0.06]
    pose: [1.221, 5.214, 0.866, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.351, 1.142, 0.06]
    pose: [1.221, 5.214, 1.326, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.351, 1.142, 0.06]
    pose: [1.221, 5.214, 1.575, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [0.351, 1.142, 0.06]
    pose: [1.221, 5.214, 0.473, 0.7071068, 0.0, 0.0, -0.7071068]
  - type: box
    size: [1.077, 0.691, 0.734]
    pose: [3.553, 2.057, 0.367, 0.9776447, 0.0, 0.0, 0.2102638]
  - type: box
    size: [1.171, 0.666, 0.731]
    pose: [2.308, 2.408, 0.365, 0.9606259, 0.0, 0.0, 0.2778449]
  - type: cylinder
    radius: 0.285
    height: 2.0
    pose: [5.54, 0.922, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.893, 0.451, 1.746]
    pose: [2.187, 1.047, 0.873, 0.9872543, 0.0, 0.0, 0.1591508]
  - type: box
    size: [0.83, 0.573, 1.26]
    pose: [1.359, 3.053, 0.63, 0.257501, 0.0, 0.0, 0.966278]
  - type: box
    size: [0.465, 0.519, 1.242]
    pose: [3.531, 0.988, 0.621, 0.8695681, 0.0, 0.0, 0.4938131]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 1.89
    add:
      name: dropped_box
      type: box
      size: [0.345, 0.455, 0.65]
      pose: [3.3, 4.2058, 0.3252, 0.8283, 0.0, 0.0, 0.5603]
options: {seed: 2400}
