# Generated dynamic problem (seed 1, index 9): room bench_s1_900; at t = 4.86 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (4.1 s).
name: dyn_1_009
robot: robuter_ulm
start:
  base: [6.891, 5.542, -0.482]
  arm: home
goal:
  end_effector:
    position: [0.343, 4.44, 0.956]
    orientation: [0.0, 0.7071068, 0.0, -0.7071068]
    orientation_tolerance: 0.05
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [10.0, 7.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [10.0, 0.1, 2.0]
    pose: [5.0, 6.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.0, 2.0]
    pose: [0.05, 3.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.0, 2.0]
    pose: [9.95, 3.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.36, 0.06, 1.768]
    pose: [0.29, 5.142, 0.884, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.36, 0.06, 1.768]
    pose: [0.29, 4.085, 0.884, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.06, 1.117, 1.768]
    pose: [0.14, 4.613, 0.884, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.36, 1.117, 0.06]
    pose: [0.29, 4.613, 0.03, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.36, 1.117, 0.06]
    pose: [0.29, 4.613, 0.726, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.36, 1.117, 0.06]
    pose: [0.29, 4.613, 1.186, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.36, 1.117, 0.06]
    pose: [0.29, 4.613, 1.738, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.36, 1.117, 0.06]
    pose: [0.29, 4.613, 0.403, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.372, 0.06, 1.629]
    pose: [9.704, 4.565, 0.815, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.372, 0.06, 1.629]
    pose: [9.704, 5.564, 0.815, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.06, 1.059, 1.629]
    pose: [9.86, 5.064, 0.815, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.372, 1.059, 0.06]
    pose: [9.704, 5.064, 0.03, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.372, 1.059, 0.06]
    pose: [9.704, 5.064, 0.693, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.372, 1.059, 0.06]
    pose: [9.704, 5.064, 1.153, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.372, 1.059, 0.06]
    pose: [9.704, 5.064, 1.599, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.372, 1.059, 0.06]
    pose: [9.704, 5.064, 0.387, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [1.052, 0.651, 0.731]
    pose: [1.48, 2.16, 0.365, 0.5434214, 0.0, 0.0, 0.83946]
  - type: box
    size: [1.175, 0.843, 0.747]
    pose: [3.92, 3.084, 0.374, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.25
    height: 2.0
    pose: [4.983, 1.247, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.441, 0.4, 1.521]
    pose: [5.612, 6.355, 0.761, 0.9151303, 0.0, 0.0, 0.4031583]
  - type: box
    size: [0.697, 0.548, 1.752]
    pose: [2.451, 1.554, 0.876, 0.5207355, 0.0, 0.0, 0.8537181]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 4.86
    add:
      name: dropped_box
      type: box
      size: [0.326, 0.324, 0.439]
      pose: [2.8233, 4.6544, 0.2196, 0.6806, 0.0, 0.0, -0.7326]
options: {seed: 900}
