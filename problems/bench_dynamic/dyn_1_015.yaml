# Generated dynamic problem (seed 1, index 15): room bench_s1_1501; at t = 0.85 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (5.6 s).
name: dyn_1_015
robot: robuter_ulm
start:
  base: [2.413, 1.041, 0.032]
  arm: home
goal:
  end_effector:
    position: [6.595, 3.493, 0.883]
    orientation: [0.0, 0.8601429, 0.0, 0.5100531]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.0, 6.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.0, 0.1, 2.0]
    pose: [4.5, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.0, 0.1, 2.0]
    pose: [4.5, 6.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [0.05, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [8.95, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.421, 0.893, 0.729]
    pose: [7.147, 3.634, 0.364, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.399, 0.06, 1.698]
    pose: [6.79, 0.31, 0.849, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.399, 0.06, 1.698]
    pose: [7.687, 0.31, 0.849, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.06, 0.958, 1.698]
    pose: [7.239, 0.14, 0.849, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.399, 0.958, 0.06]
    pose: [7.239, 0.31, 0.03, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.399, 0.958, 0.06]
    pose: [7.239, 0.31, 0.769, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.399, 0.958, 0.06]
    pose: [7.239, 0.31, 1.229, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.399, 0.958, 0.06]
    pose: [7.239, 0.31, 1.668, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.399, 0.958, 0.06]
    pose: [7.239, 0.31, 0.425, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.41, 0.865, 0.744]
    pose: [2.757, 4.593, 0.372, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.158, 0.743, 0.74]
    pose: [1.733, 3.311, 0.37, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.122, 0.604, 0.723]
    pose: [5.041, 4.837, 0.362, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.133
    height: 2.0
    pose: [8.441, 2.564, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.19
    height: 2.0
    pose: [1.924, 4.925, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.607, 0.565, 0.476]
    pose: [2.224, 5.732, 0.238, 0.9816943, 0.0, 0.0, 0.1904632]
  - type: box
    size: [0.731, 0.407, 1.198]
    pose: [6.338, 5.23, 0.599, 0.489841, 0.0, 0.0, 0.8718118]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 0.85
    add:
      name: dropped_box
      type: box
      size: [0.334, 0.372, 0.614]
      pose: [4.4969, 2.1912, 0.3072, 0.1334, 0.0, 0.0, -0.9911]
options: {seed: 1501}
