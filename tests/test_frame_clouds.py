"""A world's clouds are back-projected when read, and are the clouds an eager build made."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wbmp.perception import build_world
from wbmp.perception.camera import KinectIntrinsics, KinectNoise, backproject
from wbmp.perception.clouds import FrameClouds
from wbmp.perception.primitives import Box
from wbmp.perception.simulate import render_depth
from wbmp.problem import load_problem
from wbmp.robot import load_robot
from wbmp.transforms import make_transform, rot_y

ROOT = Path(__file__).resolve().parents[1]


def _frame():
    R0 = np.column_stack([[0, -1, 0], [0, 0, -1], [1, 0, 0]])  # optical axes in world
    T = make_transform(rot_y(np.deg2rad(15.0)) @ R0, [0.5, 2.0, 1.0])
    wall = Box([0.2, 4.0, 2.0], make_transform(np.eye(3), [3.0, 2.0, 1.0]))
    intr = KinectIntrinsics()
    return render_depth([wall], T, intr, floor=False, noise=KinectNoise(), seed=3), intr, T


def test_a_frame_is_back_projected_on_first_read_bit_for_bit():
    depth, intr, T = _frame()
    pts = np.array([[1.0, 2.0, 0.5], [1.5, 2.5, 0.7]])
    clouds = FrameClouds()
    clouds.add_depth(depth, intr, T)
    clouds.add_points(pts)
    assert len(clouds) == 2 and clouds.pending() == 1
    eager = backproject(depth, intr, T)
    assert len(eager) > 100_000  # the wall fills most of the image
    assert np.array_equal(clouds[0], eager)
    assert clouds.pending() == 0 and clouds[0] is clouds[0]  # computed once, then kept
    assert np.array_equal(clouds[1], pts)
    assert np.array_equal(np.vstack(clouds), np.vstack([eager, pts]))
    assert [len(c) for c in clouds[::-1]] == [2, len(eager)]
    # the wall's face at x = 2.9 m: every returned point lies on it, within the noise
    assert np.abs(eager[:, 0] - 2.9).max() < 0.1


def test_build_world_defers_the_clouds_of_its_kinect_views():
    problem = load_problem(ROOT / "problems" / "sim_kinect_room.yaml")
    world = build_world(problem, load_robot(problem.robot_path))
    n = len(problem.world.sensing.views)
    assert len(world.clouds) == n and world.clouds.pending() == n
    cloud = np.vstack(world.clouds)
    assert world.clouds.pending() == 0
    # the points are returns inside the room's walls, above the floor's noise
    lo, hi = np.asarray(problem.world.bounds, float)
    assert len(cloud) > n * 50_000
    assert np.all(cloud[:, :2] >= lo[:2] - 0.1) and np.all(cloud[:, :2] <= hi[:2] + 0.1)
    assert cloud[:, 2].min() > -0.1
