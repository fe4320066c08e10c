# A 0.6 m door: narrower than the 0.68 m wide base, so the table in the other room cannot be reached.
name: door_too_narrow
start: {base: [2.5, 3.0, 3.14159265], arm: home}
goal:
  end_effector: {position: [8.25, 3.0, 0.9]}
world:
  bounds: [[0, 0, 0], [10, 6, 2]]
  resolution: 0.05
  obstacles:
    - {type: box, size: [10.0, 0.1, 2.0], pose: [5.0, 0.05, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [10.0, 0.1, 2.0], pose: [5.0, 5.95, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [0.05, 3.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 6.0, 2.0], pose: [9.95, 3.0, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 2.7, 2.0], pose: [5.0, 1.35, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.1, 2.7, 2.0], pose: [5.0, 4.65, 1.0, 1, 0, 0, 0]}
    - {type: box, size: [0.8, 1.2, 0.75], pose: [8.5, 3.0, 0.375, 1, 0, 0, 0]}
  sensing: {mode: exact}
