# Generated dynamic problem (seed 1, index 18): room bench_s1_1804; at t = 1.88 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (2.0 s).
name: dyn_1_018
robot: robuter_ulm
start:
  base: [6.19, 1.723, -3.009]
  arm: home
goal:
  end_effector:
    position: [1.844, 2.981, 0.878]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [10.0, 6.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 6.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [0.05, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [9.95, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.123, 0.779, 0.729]
    pose: [1.507, 2.872, 0.364, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.378, 0.06, 1.673]
    pose: [0.299, 2.176, 0.837, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.378, 0.06, 1.673]
    pose: [0.299, 1.367, 0.837, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.06, 0.869, 1.673]
    pose: [0.14, 1.772, 0.837, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.378, 0.869, 0.06]
    pose: [0.299, 1.772, 0.03, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.378, 0.869, 0.06]
    pose: [0.299, 1.772, 0.765, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.378, 0.869, 0.06]
    pose: [0.299, 1.772, 1.225, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.378, 0.869, 0.06]
    pose: [0.299, 1.772, 1.643, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.378, 0.869, 0.06]
    pose: [0.299, 1.772, 0.423, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.324, 0.889, 0.739]
    pose: [7.773, 4.645, 0.37, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.058, 0.792, 0.749]
    pose: [4.006, 2.422, 0.375, 0.1666389, 0.0, 0.0, 0.986018]
  - type: box
    size: [1.381, 0.66, 0.728]
    pose: [2.082, 1.65, 0.364, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.128
    height: 2.0
    pose: [9.404, 5.025, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.622, 0.497, 0.613]
    pose: [7.792, 1.946, 0.307, 0.8974762, 0.0, 0.0, 0.4410629]
  - type: box
    size: [0.658, 0.583, 1.321]
    pose: [2.619, 5.354, 0.661, 0.6270054, 0.0, 0.0, 0.7790149]
  - type: box
    size: [0.569, 0.486, 1.298]
    pose: [4.024, 0.903, 0.649, 0.9697993, 0.0, 0.0, 0.2439042]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 1.88
    add:
      name: dropped_box
      type: box
      size: [0.435, 0.362, 0.452]
      pose: [4.1559, 3.4085, 0.2259, 0.9918, 0.0, 0.0, -0.1278]
options: {seed: 1804}
