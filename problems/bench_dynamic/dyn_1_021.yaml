# Generated dynamic problem (seed 1, index 21): room bench_s1_2101; at t = 2.87 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (4.1 s).
name: dyn_1_021
robot: robuter_ulm
start:
  base: [7.225, 4.756, 0.966]
  arm: home
goal:
  end_effector:
    position: [3.014, 3.093, 0.865]
world:
  bounds:
  - [0.0, 0.0, 0.0]
  - [9.5, 7.0, 2.0]
  resolution: 0.05
  obstacles:
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 0.05, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [9.5, 0.1, 2.0]
    pose: [4.75, 6.95, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.0, 2.0]
    pose: [0.05, 3.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.1, 7.0, 2.0]
    pose: [9.45, 3.5, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.048, 0.819, 0.723]
    pose: [2.8, 3.024, 0.361, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.393, 0.06, 1.803]
    pose: [0.68, 0.307, 0.901, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.393, 0.06, 1.803]
    pose: [1.587, 0.307, 0.901, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.06, 0.967, 1.803]
    pose: [1.134, 0.14, 0.901, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.393, 0.967, 0.06]
    pose: [1.134, 0.307, 0.03, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.393, 0.967, 0.06]
    pose: [1.134, 0.307, 0.698, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.393, 0.967, 0.06]
    pose: [1.134, 0.307, 1.158, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.393, 0.967, 0.06]
    pose: [1.134, 0.307, 1.773, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.393, 0.967, 0.06]
    pose: [1.134, 0.307, 0.389, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [1.097, 0.867, 0.724]
    pose: [7.131, 2.469, 0.362, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.556, 0.602, 0.735]
    pose: [1.549, 5.529, 0.367, 0.7071068, 0.0, 0.0, 0.7071068]
  - type: box
    size: [0.508, 0.481, 1.271]
    pose: [8.47, 3.992, 0.635, 0.9928409, 0.0, 0.0, 0.1194439]
  - type: box
    size: [0.954, 0.436, 1.759]
    pose: [6.09, 1.067, 0.88, 0.6929367, 0.0, 0.0, 0.7209984]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 2.87
    add:
      name: dropped_box
      type: box
      size: [0.441, 0.339, 0.653]
      pose: [5.2398, 4.1521, 0.3265, 0.999, 0.0, 0.0, 0.0457]
options: {seed: 2101}
