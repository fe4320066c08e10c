# Generated dynamic problem (seed 1, index 14): room bench_s1_1400; at t = 3.24 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (6.3 s).
name: dyn_1_014
robot: robuter_ulm
start:
  base: [5.995, 3.011, 0.079]
  arm: home
goal:
  end_effector:
    position: [0.45, 0.971, 1.009]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [7.5, 5.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [7.5, 0.1, 2.0]
    pose: [3.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [7.5, 0.1, 2.0]
    pose: [3.75, 5.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [0.05, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 5.5, 2.0]
    pose: [7.45, 2.75, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.446, 0.06, 1.674]
    pose: [0.333, 1.641, 0.837, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.446, 0.06, 1.674]
    pose: [0.333, 0.505, 0.837, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.06, 1.196, 1.674]
    pose: [0.14, 1.073, 0.837, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.446, 1.196, 0.06]
    pose: [0.333, 1.073, 0.03, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.446, 1.196, 0.06]
    pose: [0.333, 1.073, 0.779, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.446, 1.196, 0.06]
    pose: [0.333, 1.073, 1.239, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.446, 1.196, 0.06]
    pose: [0.333, 1.073, 1.644, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.446, 1.196, 0.06]
    pose: [0.333, 1.073, 0.429, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.411, 0.724, 0.74]
    pose: [2.448, 2.053, 0.37, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.068, 0.672, 0.742]
    pose: [2.771, 3.668, 0.371, 0.3676073, 0.0, 0.0, 0.9299811]
  - type: box
    size: [1.467, 0.66, 0.741]
    pose: [4.32, 3.001, 0.371, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.492, 0.559, 1.678]
    pose: [0.662, 3.978, 0.839, 0.4198178, 0.0, 0.0, 0.9076084]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 3.24
    add:
      name: dropped_box
      type: box
      size: [0.322, 0.416, 0.779]
      pose: [4.0669, 1.4326, 0.3895, 0.0782, 0.0, 0.0, 0.9969]
options: {seed: 1400}
