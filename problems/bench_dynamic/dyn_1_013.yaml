# Generated dynamic problem (seed 1, index 13): room bench_s1_1301; at t = 4.23 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (6.4 s).
name: dyn_1_013
robot: robuter_ulm
start:
  base: [7.097, 1.193, -1.229]
  arm: home
goal:
  end_effector:
    position: [1.789, 3.098, 0.902]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.5, 6.5, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 6.45, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [0.05, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 6.5, 2.0]
    pose: [9.45, 3.25, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.46, 0.856, 0.743]
    pose: [1.378, 2.795, 0.371, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.596, 0.621, 0.733]
    pose: [3.592, 1.687, 0.367, 0.8037463, 0.0, 0.0, 0.5949721]
  - type: cylinder
    radius: 0.161
    height: 2.0
    pose: [8.675, 5.505, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.708, 0.513, 1.09]
    pose: [1.513, 1.032, 0.545, 0.9786424, 0.0, 0.0, 0.2055703]
  - type: box
    size: [0.845, 0.551, 1.226]
    pose: [1.502, 5.329, 0.613, 0.0987176, 0.0, 0.0, 0.9951155]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 4.23
    add:
      name: dropped_box
      type: box
      size: [0.43, 0.442, 0.615]
      pose: [4.0941, 2.8866, 0.3077, 0.9015, 0.0, 0.0, -0.4327]
options: {seed: 1301}
