# Generated dynamic problem (seed 1, index 0): room bench_s1_000; at t = 2.91 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (2.8 s).
name: dyn_1_000
robot: robuter_ulm
start:
  base: [4.392, 1.731, -1.863]
  arm: home
goal:
  end_effector:
    position: [1.239, 5.138, 0.903]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.5, 8.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 7.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [0.05, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 8.0, 2.0]
    pose: [9.45, 4.0, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.187, 0.727, 0.745]
    pose: [1.295, 5.474, 0.372, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.448, 0.06, 1.888]
    pose: [5.997, 0.334, 0.944, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.448, 0.06, 1.888]
    pose: [6.956, 0.334, 0.944, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.06, 1.02, 1.888]
    pose: [6.476, 0.14, 0.944, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.448, 1.02, 0.06]
    pose: [6.476, 0.334, 0.03, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.448, 1.02, 0.06]
    pose: [6.476, 0.334, 0.778, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.448, 1.02, 0.06]
    pose: [6.476, 0.334, 1.238, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.448, 1.02, 0.06]
    pose: [6.476, 0.334, 1.858, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.448, 1.02, 0.06]
    pose: [6.476, 0.334, 0.429, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.385, 0.856, 0.738]
    pose: [7.168, 4.053, 0.369, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.307, 0.826, 0.724]
    pose: [6.815, 2.244, 0.362, 0.4772228, 0.0, 0.0, 0.8787823]
  - type: box
    size: [0.881, 0.438, 0.56]
    pose: [7.769, 6.529, 0.28, 0.1927217, 0.0, 0.0, 0.9812535]
  sensing:
    mode: kinect
    views:
    - [4.392, 1.731, 2.317]
    - [2.736, 3.086, 2.201]
    rate: 5.0
  unknown: free
  events:
  - at: 2.91
    add:
      name: dropped_box
      type: box
      size: [0.38, 0.489, 0.472]
      pose: [3.1279, 3.565, 0.2359, 0.1766, 0.0, 0.0, -0.9843]
options: {seed: 0}
