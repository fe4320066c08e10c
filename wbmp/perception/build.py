"""``build_world``: the occupancy map and SDF a problem implies (a :class:`World`).

Sources, applied in this order to one log-odds grid over ``world.bounds``:

1. ``occupancy_map`` (ROS map_server): occupied cells extruded to ``wall_height``,
   free cells free columns (a prior).
2. ``obstacles`` with ``sensing.mode``:
   * ``exact``: every voxel whose centre lies inside a primitive is occupied and,
     when there is no ROS map (whose unknown cells stay unknown), every other
     voxel is free;
   * ``kinect`` (default): the robot stands at each view (``robot.home(base=view)``,
     the start base when no view is given), a noisy Kinect frame of the
     primitives and the floor is rendered from ``robot.camera_pose(q)`` and
     integrated; the robot's own volume at each view is marked free. The robot
     does not see itself. Skipped when there are no
     obstacles (nothing to simulate; real data is not overwritten).
3. ``depth_frames`` (real files, optical-frame poses in world), the images of
   ``rosbag`` (poses from its tf, :mod:`wbmp.perception.rosbag`), then
   ``point_clouds`` (sensor-frame points, sensor pose in world).

Floor rule: the base drives on z = 0, so returns with world ``z < floor_height``
(default 0.05 m, one 5 cm voxel layer; Kinect floor noise at 4 m stays within
~2 cm vertically) are not inserted as hits (their rays still clear space), and in
the SDF mask the voxels with centre below ``floor_height`` count as obstacles
only when they are known occupied, never because they are unknown.
"""

from __future__ import annotations

import dataclasses
import logging
import time

import numpy as np

from wbmp.perception.camera import KinectIntrinsics, KinectNoise
from wbmp.perception.clouds import FrameClouds
from wbmp.perception.io import read_depth, read_point_cloud
from wbmp.perception.mapfile import load_map
from wbmp.perception.occupancy import OccupancyGrid, OccupancyParams
from wbmp.perception.primitives import primitives_from_problem
from wbmp.perception.rosbag import iter_bag_frames
from wbmp.perception.rosmap import extrude_into, read_map
from wbmp.perception.sdf import SignedDistanceField
from wbmp.perception.simulate import render_depth
from wbmp.perception.world_map import FLOOR_HEIGHT, World, sdf_mask, unknown_as, voxelise
from wbmp.transforms import pose_wxyz_to_matrix

log = logging.getLogger("wbmp")


def _intrinsics_for(robot) -> KinectIntrinsics:
    return KinectIntrinsics.from_any(getattr(robot, "kinect", None))


def free_robot_volume(grid, robot, q, margin: float = 0.15) -> None:
    """Mark the robot's own volume at ``q`` free (it stood there): voxels within ``margin`` m
    of its spheres and of its base box (:func:`free_base_volume`)."""
    radii = np.asarray(robot.sphere_radii, float) + margin
    grid.free_spheres(np.asarray(robot.sphere_centres(q), float), radii)
    free_base_volume(grid, robot, np.asarray(q, float)[:3])


def free_base_volume(grid, robot, base, margin: float = 0.05) -> None:
    """Mark the base box at planar pose ``base`` (x, y, θ) free, grown by ``margin`` m
    sideways and upwards. The spheres start 0.36 m above the floor: without the box the
    space under them stays unknown, which ``unknown: occupied`` counts as an obstacle
    round the very spot the robot stands on."""
    lo, hi = (np.asarray(b, float) for b in robot.base_box)
    x, y, th = (float(v) for v in base)
    c, s = np.cos(th), np.sin(th)
    T = np.array([[c, -s, 0.0, x], [s, c, 0.0, y], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    grow = np.array([margin, margin, 0.0])
    grid.free_box(T, lo - grow, hi + np.array([margin, margin, margin]))


def simulate_views(
    grid, prims, robot, views, seed=0, floor_height=FLOOR_HEIGHT, noise=True, progress=None
):
    """Render and integrate one Kinect frame per base view; returns the world clouds
    (:class:`~wbmp.perception.clouds.FrameClouds`, back-projected when read).

    The volume of the robot's collision spheres at each view is marked free
    (the robot stood there), so that ``unknown: occupied`` does not put the
    robot inside an obstacle. ``progress(stage, fraction, info)`` is told after
    each frame.
    """
    intr = _intrinsics_for(robot)
    clouds = FrameClouds()
    for i, view in enumerate(views):
        q = robot.home(base=tuple(float(v) for v in view))
        T = robot.camera_pose(q)
        depth = render_depth(prims, T, intr, noise=KinectNoise() if noise else None, seed=seed + i)
        grid.integrate_depth(depth, intr, T, floor_height=floor_height)
        free_robot_volume(grid, robot, q)
        clouds.add_depth(depth, intr, T)
        if progress is not None:
            progress("map", (i + 1) / len(views), f"Kinect frame {i + 1}/{len(views)} fused")
    return clouds


def integrate_depth_frames(grid, specs, floor_height=FLOOR_HEIGHT, progress=None) -> list:
    """Integrate problem ``depth_frames`` (DepthFrameSpec); returns the world clouds."""
    clouds = FrameClouds()
    for spec in specs:
        depth = read_depth(spec.depth, spec.depth_scale)
        intr = KinectIntrinsics.from_any(spec.intrinsics)
        intr = intr.replace(height=depth.shape[0], width=depth.shape[1])
        T = pose_wxyz_to_matrix(spec.pose)
        grid.integrate_depth(depth, intr, T, floor_height=floor_height)
        clouds.add_depth(depth, intr, T)
        if progress is not None:
            k = len(clouds)
            progress("map", k / len(specs), f"depth frame {k}/{len(specs)} fused")
    return clouds


def integrate_rosbag(grid, spec, floor_height=FLOOR_HEIGHT, progress=None) -> list:
    """Integrate the depth images of a ``world.rosbag`` (RosbagSpec); returns the world clouds."""
    clouds = FrameClouds()
    for frame in iter_bag_frames(spec):
        grid.integrate_depth(frame.depth, frame.intrinsics, frame.pose, floor_height=floor_height)
        clouds.add_depth(frame.depth, frame.intrinsics, frame.pose)
        if progress is not None:
            progress("map", None, f"bag frame {len(clouds)} fused")
    return clouds


def integrate_point_clouds(grid, specs, floor_height=FLOOR_HEIGHT) -> list:
    """Integrate problem ``point_clouds`` (PointCloudSpec); returns the world clouds."""
    clouds = FrameClouds()
    for spec in specs:
        T = pose_wxyz_to_matrix(spec.pose)
        pts = read_point_cloud(spec.file) @ T[:3, :3].T + T[:3, 3]
        grid.integrate_cloud(pts, T[:3, 3], floor_height=floor_height)
        clouds.add_points(pts)
    return clouds


def build_world(
    problem, robot=None, params: OccupancyParams | None = None, noise=True, progress=None
) -> World:
    """Build the occupancy grid and SDF of ``problem`` (see the module docstring).

    Parameters
    ----------
    problem : wbmp.problem.Problem
    robot : wbmp.robot.Robot, optional
        The robot whose Kinect takes the simulated views (``sensing.mode: kinect`` with
        obstacles); not needed otherwise.
    params : OccupancyParams, optional
    noise : bool
        Add the Kinect noise model to simulated frames (seeded by ``options.seed``).
    progress : callable(stage, fraction, info), optional
        Told after each fused Kinect / depth frame.

    Returns
    -------
    World
    """
    t_all = time.perf_counter()
    w = problem.world
    if getattr(w, "map", None) is not None:
        world = load_map(w.map, primitives_from_problem(problem))
        t_load = time.perf_counter() - t_all
        return dataclasses.replace(world, timings={"load": t_load, "total": t_load})
    grid = OccupancyGrid.from_bounds(w.bounds, w.resolution, params)
    prims = primitives_from_problem(problem)
    timings, clouds = {}, FrameClouds()
    if w.occupancy_map is not None:
        t = time.perf_counter()
        extrude_into(grid, read_map(w.occupancy_map), w.wall_height)
        timings["occupancy_map"] = time.perf_counter() - t
    t = time.perf_counter()
    if w.sensing.mode == "exact":
        if w.occupancy_map is None:  # nothing wrote the grid yet: every voxel is known free
            grid.logodds.fill(grid.l_min)
        grid.set_occupied(voxelise(grid, prims))
    elif prims:
        if robot is None:
            raise ValueError("build_world: simulated Kinect views need the robot (robot=...)")
        views = w.sensing.views or (np.asarray(problem.start.base, float),)
        seed = int(getattr(problem.options, "seed", 0))
        clouds.extend(
            simulate_views(grid, prims, robot, views, seed=seed, noise=noise, progress=progress)
        )
        free_base_volume(grid, robot, problem.start.base)  # the robot stands at its start
    timings["sensing"] = time.perf_counter() - t
    t = time.perf_counter()
    clouds.extend(integrate_depth_frames(grid, w.depth_frames, progress=progress))
    if getattr(w, "rosbag", None) is not None:
        clouds.extend(integrate_rosbag(grid, w.rosbag, progress=progress))
    clouds.extend(integrate_point_clouds(grid, w.point_clouds))
    timings["data_files"] = time.perf_counter() - t
    t = time.perf_counter()
    sdf = SignedDistanceField.from_occupancy(
        sdf_mask(grid, unknown_as(w.unknown)), grid.origin, grid.resolution
    )
    timings["sdf"] = time.perf_counter() - t
    timings["total"] = time.perf_counter() - t_all
    if log.isEnabledFor(logging.INFO):
        log.info("world %s built in %.3f s: %s", grid.shape, timings["total"], grid.counts())
    wall = w.wall_height if w.occupancy_map is not None else None
    return World(
        grid.bounds,
        grid.resolution,
        grid,
        sdf,
        prims,
        clouds,
        timings,
        unknown_as(w.unknown),
        wall_height=wall,
    )
