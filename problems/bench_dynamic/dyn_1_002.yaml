# Generated dynamic problem (seed 1, index 2): room bench_s1_200; at t = 0.75 s a box is put down on the planned base route.
# Feasible by construction: with the box present from the start it is solved (1.5 s).
name: dyn_1_002
robot: robuter_ulm
start:
  base: [6.023, 1.191, -2.6]
  arm: home
goal:
  end_effector:
    position: [1.639, 3.243, 0.917]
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
    size: [1.462, 0.635, 0.747]
    pose: [2.12, 3.229, 0.374, 0.0035771, 0.0, 0.0, 0.9999936]
  - type: box
    size: [1.077, 0.826, 0.73]
    pose: [5.35, 3.443, 0.365, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [1.568, 0.714, 0.72]
    pose: [3.904, 2.59, 0.36, 0.1356562, 0.0, 0.0, 0.990756]
  - type: box
    size: [1.422, 0.89, 0.726]
    pose: [2.709, 4.281, 0.363, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.235
    height: 2.0
    pose: [4.942, 4.793, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: cylinder
    radius: 0.135
    height: 2.0
    pose: [6.395, 2.162, 1.0, 1.0, 0.0, 0.0, 0.0]
  - type: box
    size: [0.496, 0.412, 1.69]
    pose: [6.307, 2.627, 0.845, 0.9897481, 0.0, 0.0, 0.1428242]
  - type: box
    size: [0.528, 0.492, 0.619]
    pose: [1.151, 4.836, 0.31, 0.1511925, 0.0, 0.0, 0.9885043]
  sensing: {mode: exact, rate: 5.0}
  unknown: free
  events:
  - at: 0.75
    add:
      name: dropped_box
      type: box
      size: [0.463, 0.497, 0.537]
      pose: [3.913, 1.5815, 0.2686, 0.6508, 0.0, 0.0, 0.7592]
options: {seed: 200}
