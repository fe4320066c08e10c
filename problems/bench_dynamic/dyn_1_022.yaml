# Generated dynamic problem (seed 1, index 22): room bench_s1_2200; at t = 2.76 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (4.1 s).
name: dyn_1_022
robot: robuter_ulm
start:
  base: [5.661, 1.759, 0.642]
  arm: home
goal:
  end_effector:
    position: [1.713, 3.182, 0.894]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.0, 5.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 4.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [0.05, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.0, 2.0]
    pose: [7.95, 2.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.472, 0.651, 0.744]
    pose: [1.581, 3.3, 0.372, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.397, 0.06, 1.794]
    pose: [2.456, 0.308, 0.897, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.397, 0.06, 1.794]
    pose: [3.496, 0.308, 0.897, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.06, 1.1, 1.794]
    pose: [2.976, 0.14, 0.897, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.397, 1.1, 0.06]
    pose: [2.976, 0.308, 0.03, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.397, 1.1, 0.06]
    pose: [2.976, 0.308, 0.754, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.397, 1.1, 0.06]
    pose: [2.976, 0.308, 1.214, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.397, 1.1, 0.06]
    pose: [2.976, 0.308, 1.764, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.397, 1.1, 0.06]
    pose: [2.976, 0.308, 0.417, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.116, 0.833, 0.724]
    pose: [6.752, 3.909, 0.362, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.007, 0.9, 0.737]
    pose: [1.157, 1.727, 0.369, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.164
    height: 2.0
    pose: [2.259, 1.858, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.187
    height: 2.0
    pose: [7.105, 2.745, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.583, 0.597, 0.972]
    pose: [7.001, 1.756, 0.486, 0.8516514, 0.0, 0.0, 0.5241086]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 2.76
    add:
      name: dropped_box
      type: box
      size: [0.436, 0.35, 0.63]
      pose: [3.6939, 2.5536, 0.315, 0.7147, 0.0, 0.0, 0.6994]
options: {seed: 2200}
