# Tests planning on a real ROS map (aws_small_house): the L-shaped kitchen counter's outline extrudes to a 2 m wall, so the reach goes to a free-standing table (box) in the open living area instead.
# The counter itself is added as 0.9 m boxes; the base starts in the kitchen aisle south of the counter, facing away, and must drive around it.
name: house_counter
robot: robuter_ulm
start:
  base: [0.6, -3.8, 3.14159265]
  arm: home
goal:
  end_effector:
    # 0.15 m in from the table's south edge (y = 0.4), 0.15 m above its top (0.74 m)
    position: [3.0, 0.55, 0.89]
world:
  bounds: [[-3.0, -4.5, 0.0], [7.0, 3.5, 2.0]]   # 10 x 8 m window of the 25 x 25 m map
  resolution: 0.05
  occupancy_map: maps/aws_small_house/map.yaml
  wall_height: 2.0
  obstacles:
    # kitchen counter (L-shape) as drawn in the map: the map shows only its outline
    - {type: box, size: [1.0, 2.15, 0.9], pose: [-0.3, -1.925, 0.45, 1, 0, 0, 0]}
    - {type: box, size: [1.3, 0.8, 0.9], pose: [0.85, -2.6, 0.45, 1, 0, 0, 0]}
    # free-standing table in the open area (x in [2.4, 3.6], y in [0.4, 1.2])
    - {type: box, size: [1.2, 0.8, 0.74], pose: [3.0, 0.8, 0.37, 1, 0, 0, 0]}
  sensing: {mode: exact}
  unknown: free
options:
  seed: 0
