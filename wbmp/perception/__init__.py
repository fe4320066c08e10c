"""wbmp.perception: Kinect model, depth readers, simulated Kinect, occupancy map, ROS maps, SDF.

Public API (see each module for details)::

    KinectIntrinsics, KinectNoise, backproject, register_depth_to_colour   # camera
    read_depth, read_pose_list, read_redwood_log, read_point_cloud         # io
    Box, Cylinder, Sphere, primitives_from_problem                         # primitives
    render_depth                                                           # simulate
    OccupancyGrid, OccupancyParams                                         # occupancy
    read_map, write_map, extrude_into, slice_grid                          # rosmap
    sonar_points, integrate_sonar                                          # sonar
    SignedDistanceField                                                    # sdf
    fit_plane_ransac, level_transform                                      # align
    World                                                                  # world
    build_world                                                            # build
    MapFusion, ChangedRegion                                               # incremental
"""

from wbmp.perception.align import fit_plane_ransac, level_transform
from wbmp.perception.build import build_world
from wbmp.perception.camera import (
    KinectIntrinsics,
    KinectNoise,
    backproject,
    register_depth_to_colour,
)
from wbmp.perception.incremental import ChangedRegion, MapFusion
from wbmp.perception.io import read_depth, read_point_cloud, read_pose_list, read_redwood_log
from wbmp.perception.occupancy import OccupancyGrid, OccupancyParams
from wbmp.perception.primitives import Box, Cylinder, Sphere, primitives_from_problem
from wbmp.perception.rosmap import extrude_into, read_map, slice_grid, write_map
from wbmp.perception.sdf import SignedDistanceField
from wbmp.perception.simulate import render_depth
from wbmp.perception.sonar import integrate_sonar, sonar_points
from wbmp.perception.world_map import World

__all__ = [
    "Box",
    "ChangedRegion",
    "Cylinder",
    "KinectIntrinsics",
    "KinectNoise",
    "MapFusion",
    "OccupancyGrid",
    "OccupancyParams",
    "SignedDistanceField",
    "Sphere",
    "World",
    "backproject",
    "build_world",
    "extrude_into",
    "fit_plane_ransac",
    "integrate_sonar",
    "level_transform",
    "primitives_from_problem",
    "read_depth",
    "read_map",
    "read_point_cloud",
    "read_pose_list",
    "read_redwood_log",
    "register_depth_to_colour",
    "render_depth",
    "slice_grid",
    "sonar_points",
    "write_map",
]
