# Tests planning on a map fused only from 5 real Kinect frames (slambook2 ch5 rgbd, level world frame): reach 0.15 m over the dining-table top (z = 0.75 m) 0.15 m inside its seen west boundary; unseen space counts as free.
# Fused map: table top voxels at z 0.70-0.75 m over x ~1.2-3.3, y ~1.5-2.8; chairs line its north edge. The frames look along +x from
# y ~ 3.4 m, so the west boundary is partly the cameras' field-of-view limit; the start stands in the known-free strip near the cameras.
name: kinect_room_table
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
  depth_frames:
    - {depth: data/kinect_room/depth/1.pgm, depth_scale: 1000, pose: [0.500000, 3.244457, 1.419250, 0.384186, -0.456587, 0.658427, -0.458697],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
    - {depth: data/kinect_room/depth/2.pgm, depth_scale: 1000, pose: [0.898643, 3.328536, 1.422176, 0.495360, -0.574902, 0.537658, -0.367464],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
    - {depth: data/kinect_room/depth/3.pgm, depth_scale: 1000, pose: [1.620700, 3.451724, 1.408194, 0.468017, -0.556165, 0.567323, -0.387021],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
    - {depth: data/kinect_room/depth/4.pgm, depth_scale: 1000, pose: [2.338590, 3.557088, 1.363946, 0.440597, -0.523253, 0.604205, -0.408676],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
    - {depth: data/kinect_room/depth/5.pgm, depth_scale: 1000, pose: [2.567541, 3.586555, 1.339634, 0.459466, -0.529508, 0.605209, -0.377140],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
  unknown: observe
options:
  seed: 0
