"""No unseen space, the ``wbmp solve`` part: how much of the swept volume no sensor observed."""

from __future__ import annotations

import numpy as np
import pytest

from wbmp.paths import problems_dir
from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.unseen import body_voxels, unseen_swept
from wbmp.planning.planner import Planner
from wbmp.problem import load_problem
from wbmp.robot import load_robot


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def _drive(robot, x0=1.0, x1=3.0, y=3.0, n=201):
    Q = np.repeat(robot.home(base=(x0, y, 0.0))[None, :], n, axis=0)
    Q[:, 0] = np.linspace(x0, x1, n)
    return np.linspace(0.0, 2.0, n), Q


def test_a_straight_drive_through_an_unseen_block(robot):
    """A known-free room with one never-observed slab across the route, 0.05-0.40 m high:
    the base box sweeps all of the slab within its width, nothing else is unseen."""
    res = 0.05
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [5, 6, 2]], res)
    grid.logodds[:] = grid.l_min  # every voxel seen free
    xc, yc, zc = (grid.axis_centres(a) for a in range(3))
    bx, bz = (xc > 2.0) & (xc < 2.5), (zc > 0.05) & (zc < 0.40)
    grid.logodds[np.ix_(bx, np.ones(len(yc), bool), bz)] = 0.0  # never observed
    t, Q = _drive(robot)
    rep = unseen_swept(grid, robot, t, Q)
    # expected: slab voxels whose centres lie within the base box's width (+ half a voxel)
    lo, hi = robot.base_box
    by = (yc >= 3.0 + lo[1] - res / 2) & (yc <= 3.0 + hi[1] + res / 2)
    expected = bx.sum() * by.sum() * bz.sum() * res**3
    assert rep.unseen_m3 == pytest.approx(expected, rel=1e-9)
    # first reached when the front of the base box (+ half a voxel) meets the slab's first
    # voxel centre: x + hi_x + res/2 >= 2.025
    x_first = 2.025 - hi[0] - res / 2
    i = int(np.searchsorted(Q[:, 0], x_first - 1e-9))
    assert rep.first_t_s == pytest.approx(t[i + (i % 2)], abs=0.011)  # stride 2
    assert 2.0 < rep.first_xyz[0] < 2.1 and rep.first_xyz[1] == pytest.approx(3.0, abs=0.05)
    assert rep.lo[0] == pytest.approx(2.025) and rep.hi[0] == pytest.approx(2.475)
    assert 0 < rep.unseen_m3 < rep.swept_m3
    assert rep.warning.startswith("unseen space: the motion sweeps 0.")
    # stopping short of the slab sweeps none of it
    short = unseen_swept(grid, robot, t[:40], Q[:40])  # the front stops short of it
    assert short.unseen_m3 == 0.0 and short.first_t_s is None and short.warning is None


def test_the_start_is_free_and_the_floor_is_left_out(robot):
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [5, 6, 2]], 0.05)  # nothing observed
    t, Q = _drive(robot, n=3)
    v0 = body_voxels(grid, robot, Q[0])
    zc = grid.centres(np.column_stack(np.unravel_index(v0, grid.shape)))[:, 2]
    assert zc.min() > 0.05 and zc.max() > 1.0  # the floor layer out, the mast in
    still = unseen_swept(grid, robot, t[:1], Q[:1])
    assert still.unseen_m3 == 0.0 and still.swept_m3 == 0.0


def test_sensed_problem_reports_unseen_swept_space_exact_one_none():
    planner = Planner()
    p = load_problem(problems_dir() / "sim_kinect_room.yaml").with_options(time_limit=60.0)
    sol = planner.plan(p)
    assert sol.success, sol.message
    m = sol.metrics.extra
    assert 0.0 < m["unseen_swept_m3"] < m["swept_m3"]
    assert 0.0 < m["unseen_first_t_s"] < sol.trajectory.duration
    lines = [w for w in sol.warnings if w.startswith("unseen space")]
    assert len(lines) == 1 and f"t = {m['unseen_first_t_s']:.2f} s" in lines[0]
    # the reported place is on the route: within reach of the base at that time
    i = int(np.searchsorted(sol.trajectory.t, m["unseen_first_t_s"] - 1e-9))
    q = sol.trajectory.q[i]
    assert np.hypot(m["unseen_first_x_m"] - q[0], m["unseen_first_y_m"] - q[1]) < 1.2
    # and it is unseen in the map the planner used: no evidence either way
    g = sol.world.grid
    st = g.state().reshape(-1)
    v = body_voxels(g, load_robot(p.robot_path), q)
    assert (st[v] == -1).any()
    d = sol.to_dict()
    assert d["metrics"]["unseen_swept_m3"] == m["unseen_swept_m3"]
    open_room = load_problem(problems_dir() / "open_room.yaml").with_options(time_limit=60.0)
    exact = planner.plan(open_room)
    assert exact.success and "unseen_swept_m3" not in exact.metrics.extra
    assert not exact.warnings


def test_run_steps_count_what_neither_sensor_observed(robot):
    """The run's step check: the slab of the straight drive is entered unseen unless the
    sonar band has evidence about it; space the body filled before is not counted twice."""
    from wbmp.perception.sonar_map import SonarBand
    from wbmp.run.stitch import make_trajectory
    from wbmp.run.unseen import UnseenSteps

    res = 0.05
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [5, 6, 2]], res)
    grid.logodds[:] = grid.l_min
    xc, zc = grid.axis_centres(0), grid.axis_centres(2)
    bx, bz = (xc > 2.0) & (xc < 2.5), (zc > 0.05) & (zc < 0.40)
    grid.logodds[np.ix_(bx, np.ones(grid.shape[1], bool), bz)] = 0.0
    t, Q = _drive(robot)
    tr = make_trajectory(0.0, 0.01, Q, np.gradient(Q, 0.01, axis=0), np.zeros_like(Q), robot)
    ref = unseen_swept(grid, robot, t, Q)
    band = SonarBand.for_grid(grid, (0.03, 0.50))
    steps = UnseenSteps(robot, grid, band, Q[0])
    for i in range(20, len(t), 20):  # a frame every 0.2 s
        steps.advance(tr, i)
    s = steps.summary()
    assert s["unseen_entered_m3"] == pytest.approx(ref.unseen_m3, rel=1e-9)
    assert s["unseen_entered_first_t_s"] == pytest.approx(ref.first_t_s, abs=0.021)
    # the sonar carved the slab's upper layers: they no longer count
    band.logodds[:, :, band.zc > 0.2] = band.l_miss
    again = UnseenSteps(robot, grid, band, Q[0])
    again.advance(tr, len(t) - 1)
    upper = (zc > 0.2) & bz
    assert again.summary()["unseen_entered_m3"] == pytest.approx(
        ref.unseen_m3 * (1 - upper.sum() / bz.sum()), rel=1e-9
    )


def test_sphere_voxels_equal_brute_force():
    """The voxels reached by spheres of mixed sizes are exactly those whose centres lie
    within radius + dilate of a centre (every voxel of a small grid tested)."""
    from wbmp.perception.occupancy import OccupancyGrid
    from wbmp.perception.unseen import _sphere_voxels

    grid = OccupancyGrid.from_bounds(([-0.3, -0.2, 0.0], [0.9, 1.0, 1.1]), 0.05)
    rng = np.random.default_rng(7)
    centres = rng.uniform([0.0, 0.1, 0.2], [0.6, 0.7, 0.8], size=(12, 3))
    radii = rng.choice([0.03, 0.08, 0.21], size=12) + rng.uniform(0, 0.01, 12)
    got = _sphere_voxels(grid, centres, radii, 0.025)
    inside = np.all((got >= 0) & (got < np.array(grid.shape)), axis=1)
    got = {tuple(v) for v in got[inside]}  # the grid's voxels (the caller drops the rest)
    ijk = np.stack(np.meshgrid(*[np.arange(n) for n in grid.shape], indexing="ij"), -1)
    ijk = ijk.reshape(-1, 3)
    ctr = grid.origin + (ijk + 0.5) * grid.resolution
    d = np.linalg.norm(ctr[:, None] - centres[None], axis=-1)
    want = {tuple(v) for v in ijk[(d <= radii + 0.025).any(axis=1)]}
    assert got == want and len(want) > 100
