# Generated dynamic problem (seed 1, index 5): room bench_s1_504; at t = 2.97 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (4.9 s).
name: dyn_1_005
robot: robuter_ulm
start:
  base: [1.626, 1.199, -2.691]
  arm: home
goal:
  end_effector:
    position: [5.772, 1.681, 0.904]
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
    size: [1.071, 0.755, 0.723]
    pose: [5.658, 1.325, 0.361, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.376, 0.06, 1.848]
    pose: [6.702, 3.651, 0.924, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.376, 0.06, 1.848]
    pose: [6.702, 4.771, 0.924, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.06, 1.18, 1.848]
    pose: [6.86, 4.211, 0.924, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.376, 1.18, 0.06]
    pose: [6.702, 4.211, 0.03, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.376, 1.18, 0.06]
    pose: [6.702, 4.211, 0.815, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.376, 1.18, 0.06]
    pose: [6.702, 4.211, 1.275, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.376, 1.18, 0.06]
    pose: [6.702, 4.211, 1.818, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [0.376, 1.18, 0.06]
    pose: [6.702, 4.211, 0.448, 0.0, 0.0, 0.0, 1.0]
  - type: box
    size: [1.184, 0.807, 0.741]
    pose: [1.264, 4.197, 0.37, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.388, 0.753, 0.743]
    pose: [5.434, 4.299, 0.371, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: cylinder
    radius: 0.27
    height: 2.0
    pose: [3.553, 3.777, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.179
    height: 2.0
    pose: [3.213, 1.035, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.424, 0.523, 1.711]
    pose: [4.334, 0.68, 0.855, 0.0101508, 0.0, 0.0, 0.9999485]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 2.97
    add:
      name: dropped_box
      type: box
      size: [0.368, 0.485, 0.728]
      pose: [3.5975, 1.8698, 0.3642, 0.6272, 0.0, 0.0, -0.7789]
options: {seed: 504}
