"""The run's check of the rest of the motion, and the replan's repaired seed.

Independent computations: the costmap of the whole grid's SDF mask, coal distances
to the true primitives, a Kinect frame rendered from the robot's own camera pose.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from wbmp.perception import build_world
from wbmp.perception.costmap import BaseCostmap, band_blocked
from wbmp.perception.incremental import MapFusion
from wbmp.perception.primitives import Box
from wbmp.perception.simulate import render_depth
from wbmp.perception.world_map import sdf_mask
from wbmp.planning.core.kin import planner_kinematics
from wbmp.planning.index import WorldIndex
from wbmp.planning.pipeline import start_configuration
from wbmp.planning.seed.repair import blocked_rows, path_length, repair, resample
from wbmp.planning.verify.coal_check import MotionVerifier
from wbmp.problem import load_problem
from wbmp.robot import load_robot
from wbmp.run.motion_check import MotionCheck

DYN = Path(__file__).resolve().parents[1] / "problems" / "dynamic"


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


@pytest.fixture()
def world(robot):
    w = build_world(load_problem(DYN / "box_dropped.yaml"), robot)
    return dataclasses.replace(w, primitives=[])


def _drive(q0, dist, n=40):
    """Configurations (n, 9) driving straight ahead from q0 by ``dist`` m."""
    Q = np.repeat(q0[None], n, axis=0)
    s = np.linspace(0.0, dist, n)
    Q[:, 0] += s * np.cos(q0[2])
    Q[:, 1] += s * np.sin(q0[2])
    return Q


@pytest.mark.parametrize("unknown", ["free", "occupied"])
def test_band_projection_equals_the_costmap_of_the_whole_mask(world, unknown):
    g = world.grid
    rng = np.random.default_rng(3)
    g.logodds[rng.random(g.shape) < 0.02] = 0.0  # some unknown voxels
    g.logodds[rng.random(g.shape) < 0.01] = 3.0  # some occupied ones
    want = BaseCostmap.from_mask3d(sdf_mask(g, unknown), g.origin, g.resolution).blocked
    np.testing.assert_array_equal(band_blocked(g, unknown), want)
    sl = (slice(10, 50), slice(5, 90))
    np.testing.assert_array_equal(band_blocked(g, unknown, sl), want[sl])


def test_a_low_box_ahead_is_seen_by_the_footprint_check(world, robot):
    """A 0.25 m box lies below every sphere: only the footprint can meet it."""
    problem = load_problem(DYN / "box_dropped.yaml")
    q0 = start_configuration(problem, robot)
    check = MotionCheck(robot, planner_kinematics(robot), world)
    Q = _drive(q0, 1.5)
    assert check.clearance(Q)[0] > 0.0  # the room alone: clear
    ahead = q0[:2] + 1.4 * np.array([np.cos(q0[2]), np.sin(q0[2])])
    T = np.eye(4)
    T[:3, 3] = [*ahead, 0.125]
    box = Box([0.3, 0.6, 0.25], T)
    cam = robot.camera_pose(q0)
    depth = render_depth([box], cam, noise=None)
    fusion = MapFusion(world)
    for _ in range(3):  # the mapping sensor model needs more than one hit on known free space
        check.update(fusion.integrate(depth, cam))
    clr, i, part = check.clearance(Q)
    assert part == "base" and clr < 0.0
    # the spheres alone stay clear of the map: a sphere-only check would drive on
    C = check.kin.sphere_centres_batch(Q)
    d = world.sdf.query(C.reshape(-1, 3)).reshape(C.shape[:2]) - check.radii
    assert d.min() > 0.0
    # coal: the robot at the flagged row does meet the true box
    ver = MotionVerifier(robot, np.zeros((2, 2, 2), bool), np.zeros(3), 1.0, [box], far=1.0)
    G = len(ver.radius)
    first = int(np.flatnonzero([check.clearance(Q[k : k + 1])[0] < 0.0 for k in range(len(Q))])[0])
    assert ver.geometry_distances(Q[-1], need_map=np.zeros(G, bool))[1].min() < 0.0
    assert ver.geometry_distances(Q[max(first - 8, 0)], need_map=np.zeros(G, bool))[1].min() > 0
    # the costmap kept up to date is the costmap of the whole updated grid
    g = world.grid
    want = BaseCostmap.from_mask3d(sdf_mask(g, world.unknown_as), g.origin, g.resolution)
    np.testing.assert_array_equal(check.costmap.blocked, want.blocked)


def test_the_check_along_a_motion_equals_the_plain_check_as_the_map_changes(world, robot):
    """Frame by frame the rows checked shrink and the map changes (a box is fused in):
    the cached sphere centres give the plain check's clearances bit for bit."""
    from wbmp.run.stitch import make_trajectory

    problem = load_problem(DYN / "box_dropped.yaml")
    q0 = start_configuration(problem, robot)
    Q = _drive(q0, 1.5, n=120)
    traj = make_trajectory(0.0, 0.01, Q, np.zeros_like(Q), np.zeros_like(Q), robot)
    check = MotionCheck(robot, planner_kinematics(robot), world)
    ahead = q0[:2] + 1.4 * np.array([np.cos(q0[2]), np.sin(q0[2])])
    T = np.eye(4)
    T[:3, 3] = [*ahead, 0.125]
    cam = robot.camera_pose(q0)
    depth = render_depth([Box([0.3, 0.6, 0.25], T)], cam, noise=None)
    fusion = MapFusion(world)
    seen = []
    for i in (0, 10, 20, 23, 40):
        rows = np.arange(i, len(Q), 5)
        got = check.clearances_along(traj, rows)
        want = check.clearances(Q[rows])
        np.testing.assert_array_equal(got[0], want[0])
        np.testing.assert_array_equal(got[1], want[1])
        seen.append(float(got[0].min()))
        for _ in range(2):  # the next frame sees the box (the mapping model: two hits)
            check.update(fusion.integrate(depth, cam))
    assert seen[0] > 0.0 > min(seen[1:])  # the box the frames saw is found on the way
    # a new motion (a replan's) is checked on its own centres, not the old ones
    other = make_trajectory(0.0, 0.01, Q[::-1].copy(), np.zeros_like(Q), np.zeros_like(Q), robot)
    rows = np.arange(3, len(Q), 5)
    np.testing.assert_array_equal(
        check.clearances_along(other, rows)[0], check.clearances(other.q[rows])[0]
    )


def test_repaired_path_keeps_the_old_path_outside_the_blocked_stretch(world, robot):
    problem = load_problem(DYN / "box_dropped.yaml")
    q0 = start_configuration(problem, robot)
    Q = _drive(q0, 4.0, n=400)
    T = np.eye(4)
    T[:3, 3] = [*(q0[:2] + 2.0 * np.array([np.cos(q0[2]), np.sin(q0[2])])), 0.3]
    box = Box([0.5, 0.5, 0.6], T)
    g = world.grid
    inside = np.zeros(g.shape, bool)
    from wbmp.perception.world_map import voxelise

    inside |= voxelise(g, [box])
    g.logodds[inside] = 3.0
    mask = sdf_mask(g, world.unknown_as)
    world = dataclasses.replace(
        world, sdf=type(world.sdf).from_occupancy(mask, g.origin, g.resolution)
    )
    ctx, _ = WorldIndex(world).context(robot, problem.options.clearance)
    assert blocked_rows(ctx, Q).any()
    path = repair(ctx, Q)
    assert path is not None
    np.testing.assert_array_equal(path[0], Q[0])
    np.testing.assert_allclose(path[-1], Q[-1], atol=1e-9)
    # the stretch through the box is replaced by a route whose footprint clears it
    assert not blocked_rows(ctx, path).any()
    # evenly spaced knots of the repaired path
    K = resample(path, 40)
    s = path_length(K)
    np.testing.assert_allclose(np.diff(s), s[-1] / 39, rtol=0.35)
