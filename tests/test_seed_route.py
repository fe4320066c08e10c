"""Route-guided seed on a real house map; a door the base cannot pass is named quickly."""

from pathlib import Path

import numpy as np
import pytest

from wbmp.perception import build_world
from wbmp.planning import Planner
from wbmp.planning.index import WorldIndex
from wbmp.planning.seed.base_route import base_route
from wbmp.planning.seed.lattice import SeedOptions
from wbmp.planning.seed.plan import plan_seed
from wbmp.problem import Problem, load_problem
from wbmp.robot import load_robot

ROOT = Path(__file__).parent.parent
DATA = Path(__file__).parent / "data"
#: base box in base_link (docs/design.md §2), m
BOX_X, BOX_Y = (-0.44, 0.585), (-0.34, 0.34)


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


@pytest.fixture(scope="module")
def house(robot):
    """Planning context of the whole 25 x 25 m AWS small house (unknown counts as occupied)."""
    problem = Problem.from_dict(
        {
            "start": {"base": [-7.42, -2.72, 0.0]},
            "goal": {"base": [6.12, -1.32, 1.57]},
            "world": {
                "bounds": [[-12.5, -12.5, 0.0], [12.5, 12.5, 2.0]],
                "occupancy_map": str(ROOT / "problems/maps/aws_small_house/map.yaml"),
                "sensing": {"mode": "exact"},
                "unknown": "occupied",
            },
        }
    )
    world = build_world(problem, robot)
    ctx, _ = WorldIndex(world).context(robot, 0.05)
    return ctx


def blocked_cells_under_base(ctx, poses):
    """Brute force: number of blocked costmap cells whose centre lies inside the base box."""
    cm = ctx.costmap
    xs, ys = cm.cell_centres()
    ij = np.argwhere(cm.blocked)
    pts = np.stack([xs[ij[:, 0]], ys[ij[:, 1]]], axis=1)
    hits = 0
    for x, y, th in poses[:: max(1, len(poses) // 400)]:
        d = pts - [x, y]
        c, s = np.cos(th), np.sin(th)
        lx, ly = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
        hits += int(np.sum((lx > BOX_X[0]) & (lx < BOX_X[1]) & (ly > BOX_Y[0]) & (ly < BOX_Y[1])))
    return hits


def test_long_route_follows_the_2d_route_and_clears_the_map(house):
    start, goal = np.array([-7.42, -2.72, 0.0]), np.array([6.12, -1.32, 1.57])
    route = base_route(house, start, goal, SeedOptions())
    assert route is not None
    assert np.allclose(route[0], start) and np.allclose(route[-1, :2], goal[:2], atol=1e-6)
    length = np.sum(np.hypot(*np.diff(route[:, :2], axis=0).T))
    geo = house.geodesic_from(house.footprint_centre(goal))
    i, j = house.costmap.cell_of(house.footprint_centre(start)[None])[0]
    assert geo[i, j] > 12.0  # a long drive across the house
    assert length < 1.15 * geo[i, j]
    assert blocked_cells_under_base(house, route) == 0
    # a differential drive can follow it: each step moves along the heading, or turns in place
    d = np.diff(route, axis=0)
    th = route[:-1, 2]
    lateral = -np.sin(th) * d[:, 0] + np.cos(th) * d[:, 1]
    assert np.abs(lateral).max() < 1e-6


def test_seed_has_the_start_and_the_goal_arm(house, robot):
    qs, qg = robot.home(np.array([-7.42, -2.72, 0.0])), robot.home(np.array([-3.07, -1.02, 0.0]))
    qg[3:] += 0.3
    seed = plan_seed(house, qs, qg, 40)
    assert seed.shape == (40, 9)
    assert np.allclose(seed[0], qs) and np.allclose(seed[-1, 3:], qg[3:])


def test_no_2d_route_means_no_seed(house, robot):
    # a free pocket outside the house's walls is not connected to the start
    qs = robot.home(np.array([-7.42, -2.72, 0.0]))
    assert base_route(house, qs[:3], np.array([11.5, 11.5, 0.0]), SeedOptions()) is None


def test_door_too_narrow_for_the_base_is_named_in_under_a_second(robot):
    problem = load_problem(DATA / "problems/door_too_narrow.yaml")
    world = build_world(problem, robot)
    sol = Planner(robot).plan(problem, world=world)
    assert sol.status == "unreachable_goal"
    assert "passage at (4.9" in sol.message or "passage at (5.0" in sol.message
    width = float(sol.message.split(" is ")[1].split(" m wide")[0])
    assert 0.5 <= width <= 0.6  # the door is 0.6 m; the base is 0.68 m wide
    assert "the base needs 0.73 m" in sol.message
    assert sol.timing_s.total < 1.0


def test_seed_knots_meet_the_arc_condition_and_grow_with_the_route(house, robot):
    qs = robot.home(np.array([-7.42, -2.72, 0.0]))
    long = plan_seed(house, qs, robot.home(np.array([6.12, -1.32, 1.57])), None)
    short = plan_seed(house, qs, robot.home(np.array([-3.07, -1.02, 0.0])), None)
    from wbmp.planning.seed.knots import BASE_SPACING, route_length

    assert len(short) == 30 and len(long) == 80  # ~6 m and ~15 m routes at 0.25 m a knot
    for seed in (short, long):
        # at most BASE_SPACING of base travel per interval, and not twice as many knots
        per = route_length(seed[:, :3]) / (len(seed) - 1)
        assert BASE_SPACING / 2 < per <= BASE_SPACING * 1.01  # (the knots follow arcs)
        d = np.diff(seed[:, :3], axis=0)
        mid = seed[:-1, 2] + 0.5 * d[:, 2]
        # chord of each interval along the mid heading (thesis eq. 2.9): no sideways part
        lateral = -np.sin(mid) * d[:, 0] + np.cos(mid) * d[:, 1]
        assert np.abs(lateral).max() < 1e-3


def test_long_drive_is_a_base_only_part_then_a_whole_body_window(house, robot):
    from wbmp.planning.seed.knots import route_length
    from wbmp.planning.seed.plan import WINDOW, plan_seed_split

    qs = robot.home(np.array([-7.42, -2.72, 0.0]))
    qg = robot.home(np.array([6.12, -1.32, 1.57]))
    qg[3:] += 0.4
    prefix, seed = plan_seed_split(house, qs, qg, None)
    assert prefix is not None and np.allclose(prefix[0], qs)
    assert np.allclose(prefix[-1], seed[0])  # the window starts where the drive ends
    assert np.allclose(prefix[:, 3:], qs[3:])  # the arm rests while the base drives
    assert route_length(seed[:, :3]) <= WINDOW + 0.5
    assert len(seed) == 30 and np.allclose(seed[-1, 3:], qg[3:])  # a 5 m window at 0.25 m a knot
    d = np.diff(prefix[:, :3], axis=0)
    mid = prefix[:-1, 2] + 0.5 * d[:, 2]
    assert np.abs(-np.sin(mid) * d[:, 0] + np.cos(mid) * d[:, 1]).max() < 1e-6
    # a short drive is one whole-body seed
    prefix, seed = plan_seed_split(house, qs, robot.home(np.array([-3.07, -1.02, 0.0])), None)
    assert prefix is None and len(seed) == 30


def test_knots_resampled_along_arcs_stay_on_the_drive():
    from wbmp.planning.pipeline import denser_knots
    from wbmp.planning.seed.knots import KNOT_COUNTS, resample_arcs

    # a quarter circle of radius 2 m (forwards, turning left), then 1 m straight back
    th = np.linspace(0.0, np.pi / 2, 6)
    arc = np.column_stack([2 * np.sin(th), 2 * (1 - np.cos(th)), th])
    back = np.array([[2.0, 2.0 - 0.5 * i, np.pi / 2] for i in range(1, 3)])
    base = np.vstack([arc, back])
    Q = np.hstack([base, np.linspace(0, 1, len(base))[:, None] * np.ones((1, 6))])
    R = resample_arcs(Q, 25)
    assert R.shape == (25, 9)
    np.testing.assert_allclose(R[[0, -1]], Q[[0, -1]])
    on_arc = R[:, 0] < 2.0 - 1e-9  # before the straight part (x = 2 m)
    # the new knots lie on the circle, at the heading of its tangent
    np.testing.assert_allclose(np.hypot(R[on_arc, 0], R[on_arc, 1] - 2.0), 2.0, atol=1e-9)
    np.testing.assert_allclose(np.sin(R[on_arc, 2]), R[on_arc, 0] / 2.0, atol=1e-9)
    # every new interval within one old one is an arc (no chord part across its mid
    # heading); the one across the change from turning forwards to driving back, nearly
    d = np.diff(R[:, :3], axis=0)
    mid = R[:-1, 2] + 0.5 * d[:, 2]
    lateral = np.sort(np.abs(-np.sin(mid) * d[:, 0] + np.cos(mid) * d[:, 1]))
    assert lateral[-2] < 1e-9 and lateral[-1] < 5e-3
    assert np.all(np.diff(R[:, 3]) >= -1e-12)  # the arm moves on monotonically
    assert denser_knots(KNOT_COUNTS[0]) == KNOT_COUNTS[1]
    assert denser_knots(KNOT_COUNTS[-1]) is None
