# Tests planning from a ROS recording (DESIGN.md §3.3) instead of frame files: kinect_room_table from a bag. The same 5 real Kinect
# frames (slambook2 ch5 rgbd, MIT) as a ROS 1 bag written by another tool (rosbags): 32FC1 depth in metres with NaN
# where there is no reading, CameraInfo K, and /tf world -> kinect_depth_optical_frame 30 ms before and after each
# image. The fused map equals kinect_room_table's voxel for voxel; the goal and start are that problem's.
# Try: wbmp solve problems/kinect_room_bag.yaml --bag plan/   (docs/rosbag.md)
name: kinect_room_bag
robot: robuter_ulm
start:
  base: [2.0, 3.5, -2.749]
  arm: home
goal:
  end_effector:
    position: [1.85, 2.0, 0.9]
world:
  bounds: [[0, 0, 0], [6.5, 6.0, 2.0]]
  resolution: 0.05
  rosbag:
    path: data/kinect_room/kinect_room_32fc1.bag
    depth_topic: /camera/depth_registered/image
    camera_info_topic: /camera/depth_registered/camera_info
    world_frame: world
  unknown: free
options:
  seed: 0
