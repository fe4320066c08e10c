"""The sonar ring: beam cones against brute-force ray casts, seeded noise, firing schedule,
the band evidence a reading carves and marks, and the low box only the sonars can hear.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from wbmp.cli import main
from wbmp.perception.camera import KinectIntrinsics, valid_mask
from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.primitives import Box, Cylinder, primitive_from_spec, ray_cast
from wbmp.perception.simulate import render_depth
from wbmp.perception.sonar import (
    SonarModel,
    cone_first_echo,
    ring_ranges,
    sonar_axes,
    sonar_origins,
)
from wbmp.perception.sonar_map import FREE_MARGIN, MARK_RANGE, SonarBand
from wbmp.problem import load_problem
from wbmp.robot import load_robot
from wbmp.transforms import pose_wxyz_to_matrix

LOW_BOX = Path(__file__).resolve().parents[1] / "problems" / "dynamic" / "low_box.yaml"
HALF = np.deg2rad(15.0)


def _T(x, y, z, yaw=0.0):
    return pose_wxyz_to_matrix([x, y, z, np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])


def _brute(prims, o, a, half, n_alpha=48, n_phi=1440):
    """Smallest ray_cast hit over a dense fan filling the cone (rim included)."""
    a = a / np.linalg.norm(a)
    u = np.cross(a, [0.0, 0.0, 1.0]) if abs(a[2]) < 0.9 else np.cross(a, [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    al = np.linspace(0.0, half, n_alpha)[:, None]
    ph = np.linspace(0.0, 2 * np.pi, n_phi, endpoint=False)[None, :]
    d = (
        np.cos(al)[..., None] * a
        + (np.sin(al) * np.cos(ph))[..., None] * u
        + (np.sin(al) * np.sin(ph))[..., None] * v
    ).reshape(-1, 3)
    return float(ray_cast(prims, o, d).min())


CASES = [
    # (primitive, sensor origin, axis): in front, off-axis reaching into the cone, rotated,
    # above / below the axis, a cylinder beside the axis, nothing in the cone
    (Box([0.5, 0.5, 0.35], _T(1.5, 0.0, 0.175)), [0, 0, 0.43], [1, 0, 0]),
    (Box([0.3, 0.3, 1.0], _T(1.2, 0.45, 0.5)), [0, 0, 0.43], [1, 0, 0]),
    (Box([0.4, 0.2, 0.6], _T(1.0, -0.3, 0.3, 0.7)), [0, 0, 0.43], [1, 0, 0]),
    (Box([0.2, 0.6, 0.35], _T(0.9, 0.1, 0.175, -0.4)), [0.1, 0.2, 0.43], [0.9, 0.3, 0]),
    (Box([1.0, 1.0, 0.1], _T(1.2, 0.0, 0.8)), [0, 0, 0.43], [1, 0, 0]),
    (Cylinder(0.1, 1.8, _T(1.3, 0.38, 0.9)), [0, 0, 0.43], [1, 0, 0]),
    (Cylinder(0.25, 0.3, _T(0.8, -0.1, 0.15)), [0, 0, 0.43], [1, 0, 0]),
    (Cylinder(0.05, 2.0, _T(0.5, 0.6, 1.0)), [0, 0, 0.43], [0, 1, 0]),
    (Box([0.3, 0.3, 0.3], _T(0.0, 1.5, 0.15)), [0, 0, 0.43], [1, 0, 0]),
]


@pytest.mark.parametrize("prim, o, a", CASES)
def test_first_echo_equals_a_dense_fan_of_ray_casts(prim, o, a):
    o, a = np.asarray(o, float), np.asarray(a, float) / np.linalg.norm(a)
    got = cone_first_echo([prim], o, a, HALF)
    ref = _brute([prim], o, a, HALF)
    if not np.isfinite(ref):
        assert not np.isfinite(got)
        return
    # both over-estimate the true first echo only by the sampling of the cone (the fan's
    # 0.31 deg steps, the rim's 1 deg): a few mm at these ranges
    assert got == pytest.approx(ref, abs=4e-3)
    # and the echo is a point of the primitive inside the cone
    assert 0.3 < got < 3.0


def test_a_low_box_is_heard_from_0_29_m_on_not_nearer():
    """The beam's lower edge falls 15 deg: from 0.4285 m it reaches 0.35 m 0.293 m ahead."""
    o = np.array([0.0, 0.0, 0.4285])
    drop = 0.4285 - 0.35
    d_edge = drop / np.tan(HALF)
    assert d_edge == pytest.approx(0.293, abs=1e-3)
    for d, heard in ((d_edge - 0.03, False), (d_edge + 0.01, True), (1.0, True)):
        box = Box([0.02, 0.6, 0.35], _T(d + 0.01, 0.0, 0.175))  # top face from d to d + 0.02
        r = cone_first_echo([box], o, np.array([1.0, 0.0, 0.0]), HALF)
        assert np.isfinite(r) == heard
        if heard:  # the box's near top edge
            assert r == pytest.approx(np.hypot(d, drop), abs=2e-3)
    # a deeper box is heard once its top reaches past the edge: at the edge's slant range
    box = Box([0.12, 0.6, 0.35], _T(d_edge - 0.05 + 0.06, 0.0, 0.175))
    r = cone_first_echo([box], o, np.array([1.0, 0.0, 0.0]), HALF)
    assert r == pytest.approx(np.hypot(d_edge, drop), abs=2e-3)


def test_range_limits_and_seeded_noise():
    robot = load_robot("robuter_ulm")
    wall = Box([0.1, 6.0, 2.0], _T(2.0, 0.0, 1.0))
    m = SonarModel()
    front = np.flatnonzero(np.abs(robot.sonars[:, 3]) < 1e-6)
    exact = ring_ranges([wall], (0.0, 0.0, 0.0), robot.sonars, m, which=front)
    np.testing.assert_allclose(exact, 1.95 - robot.sonars[front, 0], atol=1e-9)
    a = ring_ranges([wall], (0, 0, 0), robot.sonars, m, np.random.default_rng(3), front)
    b = ring_ranges([wall], (0, 0, 0), robot.sonars, m, np.random.default_rng(3), front)
    c = ring_ranges([wall], (0, 0, 0), robot.sonars, m, np.random.default_rng(4), front)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    rng = np.random.default_rng(0)
    errs = np.concatenate(
        [ring_ranges([wall], (0, 0, 0), robot.sonars, m, rng, front) - exact for _ in range(400)]
    )
    assert errs.std() == pytest.approx(m.range_sigma, rel=0.1)
    assert abs(errs.mean()) < 3 * m.range_sigma / np.sqrt(len(errs)) + 1e-4
    # nearer than the minimum reads the minimum, nothing within the gate reads inf
    near = Box([0.1, 6.0, 2.0], _T(0.68, 0.0, 1.0))
    assert (ring_ranges([near], (0, 0, 0), robot.sonars, m, which=front) == m.min_range).all()
    far = Box([0.1, 6.0, 2.0], _T(4.5, 0.0, 1.0))
    assert np.isinf(ring_ranges([far], (0, 0, 0), robot.sonars, m, which=front)).all()


def test_firing_schedule_covers_the_ring_and_the_front_every_group():
    robot = load_robot("robuter_ulm")
    m = SonarModel()
    f = m.firings(0.0, m.groups * m.group_period)
    assert [t for _, t, _ in f] == pytest.approx([0.04, 0.08, 0.12, 0.16, 0.20, 0.24])
    fired = np.concatenate([m.group_members(g, 24) for _, _, g in f])
    assert sorted(fired) == list(range(24))  # every sonar once per 0.24 s
    front = set(np.flatnonzero(np.abs(robot.sonars[:, 3]) < 1e-6))
    assert all(front & set(m.group_members(g, 24)) for _, _, g in f)  # front heard each 40 ms
    # consecutive windows neither repeat nor skip a firing
    n = [k for k, _, _ in m.firings(0.0, 0.1) + m.firings(0.1, 0.3)]
    assert n == list(range(1, 8))


@pytest.fixture()
def band():
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [4, 4, 2]], 0.05)
    return grid, SonarBand.for_grid(grid, (0.03, 0.50))


def _voxel(band, p):
    i = np.floor((np.asarray(p) - band.origin) / band.resolution).astype(int)
    k = int(np.flatnonzero(band.layers == i[2])[0])
    return i[0], i[1], k


def test_a_reading_carves_its_cone_and_marks_its_arc(band):
    grid, b = band
    m = SonarModel()
    o, a = np.array([1.0, 2.0, 0.4285]), np.array([1.0, 0.0, 0.0])
    r = 1.0
    b.insert(o, a, r, m)
    L = b.logodds
    on_axis = lambda d, ang=0.0, z=0.4285: L[  # noqa: E731
        _voxel(b, [o[0] + d * np.cos(ang), o[1] + d * np.sin(ang), z])
    ]
    # free: inside the cone, nearer than the echo minus the margin
    for d in (0.4, 0.7, r - FREE_MARGIN - 0.06):
        assert on_axis(d) == pytest.approx(b.l_miss)
    assert on_axis(0.9, np.deg2rad(8)) == pytest.approx(b.l_miss)
    # the arc at the echo's range, across the beam: occupied after one reading
    for ang in (0.0, np.deg2rad(10), np.deg2rad(-14)):
        assert on_axis(r, ang) == pytest.approx(b.l_hit)
    assert b.blocked()[_voxel(b, [o[0] + r, o[1], 0.4])[:2]]
    # untouched: behind the echo, outside the cone, nearer than the minimum range,
    # and the floor side of the band below the beam near the sensor
    assert on_axis(r + 0.15) == 0.0
    assert on_axis(0.6, np.deg2rad(25)) == 0.0
    assert on_axis(0.1) == 0.0
    assert on_axis(0.5, 0.0, 0.1) == 0.0
    # the blocked columns are those of the arc only
    cols = np.argwhere(b.blocked())
    xs = b.origin[0] + (cols[:, 0] + 0.5) * b.resolution - o[0]
    ys = b.origin[1] + (cols[:, 1] + 0.5) * b.resolution - o[1]
    rho = np.hypot(xs, ys)
    assert (rho > r * np.cos(HALF) - 0.08).all() and (rho < r + 0.08).all()


def test_no_echo_carves_to_the_gate_far_echo_marks_nothing_map_explains(band):
    grid, b = band
    m = SonarModel()
    o, a = np.array([0.5, 2.0, 0.4285]), np.array([1.0, 0.0, 0.0])
    b.insert(o, a, np.inf, m)
    assert b.logodds[_voxel(b, [0.5 + 2.9, 2.0, 0.4285])] == pytest.approx(b.l_miss)
    assert not b.blocked().any()
    b.insert(o, a, MARK_RANGE + 0.2, m)  # a far echo: carve only
    assert not b.blocked().any()
    # an echo from a wall the map holds marks nothing; the same echo unexplained does
    wall = grid.centres(np.argwhere(np.ones(grid.shape, bool)))
    occ = np.abs(wall[:, 0] - 1.525) < 0.03
    grid.logodds.reshape(-1)[np.flatnonzero(occ)] = grid.l_max
    assert not b.insert(o, a, 1.0, m, grid=grid)
    assert not b.blocked().any()
    assert b.insert(o, a, 1.0, m, grid=None) and b.blocked().any()


# ---------------------------------------------------------------- the low box
@pytest.fixture(scope="module")
def low_box_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("low_box") / "run.json"
    code = main(["run", str(LOW_BOX), "-o", str(out), "-q"])
    return code, json.loads(out.read_text())


def test_low_box_is_under_the_kinect_and_heard_by_the_sonars(low_box_run):
    code, d = low_box_run
    p = load_problem(LOW_BOX)
    robot = load_robot(p.robot_path)
    ev = p.world.events[0]
    box = primitive_from_spec(ev.add)
    t = np.asarray(d["trajectory"]["t"])
    Q = np.asarray(d["trajectory"]["q"])
    # the box appears within 1 m of the base's centre, on its route
    q_ev = Q[np.searchsorted(t, ev.at)]
    near = box.T[0, 3] - box.size[0] / 2 - q_ev[0]
    assert 0.6 < near < 1.0
    # the Kinect sees nothing of it from any pose until the base has stopped for it
    intr = KinectIntrinsics.from_any(robot.kinect)
    t_stop = d["replans"][0]["t"] + d["replans"][0]["brake_time_s"]
    for ti in np.arange(ev.at, t_stop + 0.25, 0.05):
        q = Q[min(np.searchsorted(t, ti), len(t) - 1)]
        depth = render_depth([box], robot.camera_pose(q), intr, floor=False)
        assert not valid_mask(depth, intr).any(), ti
    # while the front sonars hear it at once
    front = np.flatnonzero(np.abs(robot.sonars[:, 3]) < 1e-6)
    r = ring_ranges([box], q_ev[:3], robot.sonars, which=front)
    assert np.isfinite(r).all() and (r < 0.4).all()
    o = sonar_origins(q_ev[:3], robot.sonars)[front]
    ax = sonar_axes(q_ev[:3], robot.sonars)[front]
    assert np.allclose(ax[:, 0], 1.0, atol=0.01) and (o[:, 0] < box.T[0, 3]).all()
    # the sonars blocked the costmap by the first check, which made the base replan
    extra = d["metrics"]
    assert extra["sonar_first_block_t_s"] <= 0.2 + 1e-9
    assert d["replans"] and "(base)" in d["replans"][0]["trigger"]


def test_low_box_run_makes_no_contact(low_box_run):
    code, d = low_box_run
    extra = d["metrics"]
    assert extra["min_clearance_truth_m"] > 0.0
    assert extra["sonar_echoes"] > 0 and extra["sonar_arcs_marked"] >= 1
    # an exact map: every voxel known from the start, no step enters unseen space
    assert extra["unseen_entered_m3"] == 0.0 and extra["unseen_entered_steps"] == 0
    # stopped or went round: either way at rest at the end and exit code as the status
    assert np.abs(np.asarray(d["trajectory"]["qd"])[-1]).max() < 1e-6
    assert code == (0 if d["success"] else 1)


def test_readings_taken_before_a_frame_are_those_fired_at_it():
    """A run takes the ring's readings before it times a frame's processing
    (``RunSonar.measure``) and puts them in after the Kinect fusion (``advance``): the
    band, the costmap overlay, the echoes and the counts are those of firing each group
    at ``advance`` (the readings of the true scene alone do not depend on the map)."""
    import dataclasses

    from wbmp.perception.build import build_world
    from wbmp.planning.core.kin import planner_kinematics
    from wbmp.planning.pipeline import start_configuration
    from wbmp.run.motion_check import MotionCheck
    from wbmp.run.sonar import RunSonar
    from wbmp.run.stitch import make_trajectory
    from wbmp.run.true_scene import TrueScene

    p = load_problem(LOW_BOX)
    robot = load_robot(p.robot_path)
    world = dataclasses.replace(build_world(p, robot), primitives=[])
    q0 = start_configuration(p, robot)
    n = 121  # 1.2 s driving ahead at 0.5 m/s, through the low box's place
    Q = np.repeat(q0[None], n, axis=0)
    s = 0.5 * 0.01 * np.arange(n)
    Q[:, 0] += s * np.cos(q0[2])
    Q[:, 1] += s * np.sin(q0[2])
    qd = np.zeros_like(Q)
    qd[:, 0], qd[:, 1] = 0.5 * np.cos(q0[2]), 0.5 * np.sin(q0[2])
    traj = make_trajectory(0.0, 0.01, Q, qd, np.zeros_like(Q), robot)
    scene = TrueScene(p.world)
    kin = planner_kinematics(robot)
    a = RunSonar(robot, world, MotionCheck(robot, kin, world), scene, 5)
    b = RunSonar(robot, world, MotionCheck(robot, kin, world), scene, 5)
    for t in np.arange(0.1, 1.2 + 1e-9, 0.1):
        b.measure(traj, t)
        assert a.advance(traj, t) == b.advance(traj, t)
        np.testing.assert_array_equal(a.band.logodds, b.band.logodds)
        np.testing.assert_array_equal(a.check.overlay, b.check.overlay)
    np.testing.assert_array_equal(a.returns(), b.returns())
    assert (a.readings, a.echoes, a.arcs, a.changes) == (b.readings, b.echoes, b.arcs, b.changes)
    assert a.echoes > 0 and a.check.overlay.any()  # the ring heard the box and blocked cells
