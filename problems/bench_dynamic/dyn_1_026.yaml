# Generated dynamic problem (seed 1, index 26): room bench_s1_2600; at t = 2.92 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (4.5 s).
name: dyn_1_026
robot: robuter_ulm
start:
  base: [1.328, 4.29, 1.728]
  arm: home
goal:
  end_effector:
    position: [6.449, 4.441, 0.913]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [8.0, 6.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [8.0, 0.1, 2.0]
    pose: [4.0, 6.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [0.05, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [7.95, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.487, 0.749, 0.74]
    pose: [6.48, 5.081, 0.37, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.118, 0.871, 0.722]
    pose: [4.62, 1.872, 0.361, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.554, 0.704, 0.729]
    pose: [2.116, 1.732, 0.364, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.398, 0.835, 0.737]
    pose: [2.66, 5.283, 0.369, 0.3263717, 0.0, 0.0, 0.9452415]
  - type: box
    size: [0.415, 0.458, 1.393]
    pose: [5.758, 1.638, 0.696, 0.8568346, 0.0, 0.0, 0.5155914]
  - type: box
    size: [0.412, 0.512, 1.691]
    pose: [4.364, 5.774, 0.846, 0.0288803, 0.0, 0.0, 0.9995829]
  - type: box
    size: [0.536, 0.589, 0.958]
    pose: [3.661, 1.421, 0.479, 0.9326992, 0.0, 0.0, 0.3606553]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 2.92
    add:
      name: dropped_box
      type: box
      size: [0.412, 0.32, 0.739]
      pose: [3.7169, 4.0326, 0.3696, 0.2498, 0.0, 0.0, 0.9683]
options: {seed: 2600}
