name: perception_kinect_room
robot: robuter_ulm
start: {base: [1.0, 3.0, 0.0], arm: home}
goal: {base: [2.0, 3.0, 0.0]}
world:
  bounds: [[0, 0, 0], [6.5, 6.0, 2.0]]
  resolution: 0.05
  unknown: free
  depth_frames:
    - {depth: ../../../problems/data/kinect_room/depth/1.pgm, depth_scale: 1000, pose: [0.500000, 3.244457, 1.419250, 0.384186, -0.456587, 0.658427, -0.458697],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
    - {depth: ../../../problems/data/kinect_room/depth/2.pgm, depth_scale: 1000, pose: [0.898643, 3.328536, 1.422176, 0.495360, -0.574902, 0.537658, -0.367464],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
    - {depth: ../../../problems/data/kinect_room/depth/3.pgm, depth_scale: 1000, pose: [1.620700, 3.451724, 1.408194, 0.468017, -0.556165, 0.567323, -0.387021],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
    - {depth: ../../../problems/data/kinect_room/depth/4.pgm, depth_scale: 1000, pose: [2.338590, 3.557088, 1.363946, 0.440597, -0.523253, 0.604205, -0.408676],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
    - {depth: ../../../problems/data/kinect_room/depth/5.pgm, depth_scale: 1000, pose: [2.567541, 3.586555, 1.339634, 0.459466, -0.529508, 0.605209, -0.377140],
       intrinsics: {fx: 518.0, fy: 519.0, cx: 325.5, cy: 253.5}}
