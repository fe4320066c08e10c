"""The look-ahead rule of a run: what the sensors can reach, presumed unseen space, seen again."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbmp.perception import build_world
from wbmp.perception.camera import KinectIntrinsics
from wbmp.perception.incremental import MapFusion
from wbmp.perception.primitives import Box
from wbmp.perception.simulate import render_depth
from wbmp.perception.sonar_map import SonarBand
from wbmp.problem import Problem
from wbmp.robot import load_robot
from wbmp.run.look import TURN_SHARE, turn_in_place
from wbmp.run.lookahead import Lookahead, SensorReach, in_view
from wbmp.run.stitch import make_trajectory
from wbmp.run.unseen import UnseenSteps


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def _empty_room(robot, start, size):
    """The exact world of an empty room ``size`` (2,) m, 2 m high, the base at ``start``."""
    problem = Problem.from_dict(
        {
            "start": {"base": list(start)},
            "goal": {"base": [1.0, 1.0, 0.0]},
            "world": {"bounds": [[0, 0, 0], [*size, 2]], "sensing": {"mode": "exact"}},
        }
    )
    return build_world(problem, robot)


def _cloud(depth, T, intr):
    """World points (K, 3) of the valid pixels of ``depth`` (H, W) seen from ``T``."""
    v, u = np.nonzero(np.isfinite(depth) & (depth > 0))
    z = depth[v, u]
    pc = np.column_stack([(u - intr.cx) / intr.fx * z, (v - intr.cy) / intr.fy * z, z])
    return pc @ T[:3, :3].T + T[:3, 3]


def test_reach_is_what_rendered_frames_show(robot):
    """The floor seen nearest the base lies on the start disc's edge; in a room whose far
    wall lies beyond the Kinect's range, a frame observes space below the camera's height
    in front of it and none above (no pixel returns there): z_top is that height."""
    q = robot.home(base=(1.0, 2.0, 0.0))
    reach = SensorReach.of(robot, q)
    T = robot.camera_pose(q)
    intr = KinectIntrinsics()
    floor = _cloud(render_depth([], T, intr), T, intr)
    d = np.hypot(floor[:, 0] - 1.0, floor[:, 1] - 2.0)
    assert d.min() == pytest.approx(reach.start_radius, abs=0.01)
    assert reach.z_top == pytest.approx(T[2, 3])
    world = _empty_room(robot, (1.0, 2.0, 0.0), (9, 4))
    world.grid.logodds[:] = 0.0  # nothing observed yet
    wall = Box(size=np.array([0.1, 4.0, 2.0]), T=np.eye(4))  # x = 8.95 m: 7.5 m away
    wall.T[:3, 3] = [8.95, 2.0, 1.0]
    MapFusion(world).integrate(render_depth([wall], T, intr), T)
    grid = world.grid
    # (x, z): rays through the first two end on the floor within range
    for x, z, seen in ((2.5, 0.3, True), (3.5, 0.15, True), (3.5, reach.z_top + 0.1, False)):
        flat, _ = grid.flat_index(np.array([[x, 2.0, z]]))
        assert (grid.logodds.reshape(-1)[flat[0]] != 0.0) == seen, (x, z)
    inside = np.array([[1.5, 2.0, 0.3], [9.0, 9.0, reach.z_top + 0.01], [9.0, 9.0, 0.3]])
    assert reach.blind(inside).tolist() == [True, True, False]


def _drive(robot, grid, x0=1.0, x1=4.0, y=3.0, n=301):
    Q = np.repeat(robot.home(base=(x0, y, 0.0))[None, :], n, axis=0)
    Q[:, 0] = np.linspace(x0, x1, n)
    dt = 3.0 / (n - 1)
    return make_trajectory(0.0, dt, Q, np.gradient(Q, dt, axis=0), np.zeros_like(Q), robot)


def test_unseen_space_ahead_is_presumed_within_the_horizon_only(robot):
    """A known-free room with a never-observed slab across the route at x = 3.0-3.3 m:
    the look-ahead finds it only once the body would reach it within the horizon, at
    the time the base box reaches it; presumed, it is an obstacle in the SDF and is
    counted as unseen when entered until a sensor observes it."""
    world = _empty_room(robot, (1.0, 3.0, 0.0), (6, 6))
    grid = world.grid
    xc, zc = grid.axis_centres(0), grid.axis_centres(2)
    slab = (xc > 3.0) & (xc < 3.3)
    low = (zc > 0.05) & (zc < 0.4)
    grid.logodds[np.ix_(slab, np.ones(grid.shape[1], bool), low)] = 0.0
    tr = _drive(robot, grid)
    band = SonarBand.for_grid(grid, (0.03, 0.50))
    steps = UnseenSteps(robot, grid, band, tr.q[0], SensorReach.of(robot, tr.q[0]))
    fusion = MapFusion(world)
    look = Lookahead(robot, fusion, steps, SensorReach.of(robot, tr.q[0]), stride=1)
    front = robot.base_box[1][0]  # the base box's front, m ahead of the base centre
    t_reach = (3.0 + 0.5 * grid.resolution - front - 1.0) / 1.0  # the drive is 1 m/s
    flat, t_first = look.ahead(tr, 0, 1.0)
    assert len(flat) == 0 and t_first == np.inf  # more than 1 s ahead
    i = int(np.searchsorted(tr.t, t_reach - 0.8))
    flat, t_first = look.ahead(tr, i, 1.0)
    assert len(flat) and t_first == pytest.approx(t_reach, abs=0.03)
    c = grid.centres(np.column_stack(np.unravel_index(flat, grid.shape)))
    assert np.all((c[:, 0] > 3.0) & (c[:, 0] < 3.3) & (c[:, 2] > 0.05) & (c[:, 2] < 0.4))
    region = look.presume(flat)
    assert region.added == len(flat)
    assert world.sdf.query(c[:1])[0] < 0  # an obstacle in the SDF now
    steps.advance(tr, len(tr.t) - 1, look.still_presumed())
    assert steps.summary()["unseen_entered_m3"] >= len(flat) * grid.resolution**3 - 1e-12
    # a sensor observes one presumed voxel free: it is no longer presumed
    grid.logodds.reshape(-1)[flat[0]] = grid.l_min
    assert not look.still_presumed()[flat[0]] and look.still_presumed()[flat[1:]].all()


def test_presumed_voxels_seen_free_by_frames_are_free_again(robot):
    """Voxels in front of the camera presumed occupied become free in the SDF once frames
    of the (empty) room see through them; the SDF equals a rebuild from the mask."""
    world = _empty_room(robot, (1.0, 2.0, 0.0), (5, 4))
    grid = world.grid
    fusion = MapFusion(world)
    p = np.array([[2.6, 2.0, 0.3]])
    ijk = np.floor((p - grid.origin) / grid.resolution).astype(int)
    flat = np.ravel_multi_index(tuple(ijk.T), grid.shape)
    p = grid.centres(ijk)
    region = fusion.presume(flat, grid.l_occ + 1.0)
    assert region.added == 1 and world.sdf.query(p)[0] < 0
    T = robot.camera_pose(robot.home(base=(1.0, 2.0, 0.0)))
    for k in range(3):
        fusion.integrate(render_depth([], T, KinectIntrinsics(), seed=k), T)
    assert grid.logodds.reshape(-1)[flat[0]] < grid.l_free
    assert world.sdf.query(p)[0] > 0.2


def test_in_view_is_what_a_rendered_frame_observes(robot):
    """Voxels ``in_view`` says an unoccluded Kinect observes are exactly those a rendered
    frame of the empty room carves (up to voxels on the image's border and range edges)."""
    world = _empty_room(robot, (1.0, 3.0, 0.3), (7, 6))
    grid = world.grid
    grid.logodds[:] = 0.0
    T = robot.camera_pose(robot.home(base=(1.0, 3.0, 0.3)))
    intr = KinectIntrinsics()
    MapFusion(world).integrate(render_depth([], T, intr), T)
    ijk = np.indices(grid.shape).reshape(3, -1).T
    c = grid.centres(ijk)
    low = (c[:, 2] > 0.1) & (c[:, 2] < 0.85)  # above the floor layer, below the camera
    view = in_view(T, intr, c[low])
    carved = grid.logodds.reshape(-1)[low] < 0
    assert view.sum() > 2000
    agree = np.mean(view == carved)
    assert agree > 0.97, agree


def test_a_turn_in_place_keeps_its_limits_and_lands_on_the_heading(robot):
    """The look's turn: x, y and the arm fixed, the heading reached the shorter way, yaw
    rate and acceleration within their shares of the limits, at rest at both ends."""
    from wbmp.robot.limits import RobotLimits

    limits = RobotLimits()
    q = robot.home(base=(1.0, 2.0, 3.0))
    dt = 0.01
    tr = turn_in_place(q, -3.0, limits, dt, robot)  # +0.28 rad across the ±pi seam
    assert np.allclose(tr.q[:, [0, 1, *range(3, 9)]], q[[0, 1, *range(3, 9)]])
    assert tr.q[-1, 2] == pytest.approx(3.0 + (2 * np.pi - 6.0), abs=1e-9)
    assert np.all(np.diff(tr.q[:, 2]) >= 0)
    w = np.diff(tr.q[:, 2]) / dt
    assert np.abs(w).max() <= TURN_SHARE * limits.base_yaw_rate + 1e-9
    assert np.abs(np.diff(w) / dt).max() <= TURN_SHARE * limits.base_yaw_accel * 1.05
    assert np.all(tr.qd[[0, -1]] == 0.0)
    big = turn_in_place(q, 3.0 - 2.0, limits, dt, robot)  # 2 rad: reaches the rate limit
    wb = np.diff(big.q[:, 2]) / dt
    assert big.q[-1, 2] == pytest.approx(1.0, abs=1e-9)
    assert np.abs(wb).max() == pytest.approx(TURN_SHARE * limits.base_yaw_rate, rel=0.02)


def test_a_run_with_the_look_rule_enters_no_unseen_space():
    """A Kinect-sensed room whose route starts away from what the views saw: without the
    rule the run drives into space no sensor observed; with it (a look, presumed space)
    no stretch enters unseen space, the goal is reached and the judge finds no contact."""
    import json

    from wbmp.judge import judge
    from wbmp.problem import load_problem
    from wbmp.run import run

    problem = load_problem(Path(__file__).parent / "data" / "problems" / "look_room.yaml")
    looked = run(problem, look=True)
    s = looked.sensing
    assert looked.status == "solved" and s["looks"] >= 1
    # nothing unseen entered outside the goal's space (which the rule never presumes: the
    # final approach enters it, and the run reports it apart), and little of it
    assert s["unseen_entered_m3"] - s["unseen_goal_entered_m3"] == 0.0
    assert s["unseen_goal_entered_m3"] <= 0.001
    assert judge(problem, json.loads(looked.to_json())).ok
    blind = run(problem, look=False)
    assert blind.sensing["unseen_entered_m3"] > 0.01
