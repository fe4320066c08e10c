name: perception_ros_map
robot: robuter_ulm
start: {base: [0.0, 0.0, 0.0], arm: home}
goal: {base: [1.0, 0.0, 0.0]}
world:
  bounds: [[-5, -5, 0], [5, 5, 2]]
  resolution: 0.05
  occupancy_map: ../maps/tb3_world/map.yaml
  wall_height: 1.0
  sensing: {mode: exact}
  unknown: occupied
