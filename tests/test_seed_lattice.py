"""Lattice search through a narrow gap that needs a turn: the footprint stays off the wall."""

import numpy as np
import pytest

from wbmp.perception.costmap import BaseCostmap, footprint_clearance
from wbmp.planning.core.context import PlanningContext
from wbmp.planning.seed.base_route import _repair_target
from wbmp.planning.seed.heading_field import heading_free
from wbmp.planning.seed.lattice import LatticeSearch, SeedOptions
from wbmp.robot import load_robot

#: base box in base_link (docs/design.md §2), m
BOX_X, BOX_Y = (-0.44, 0.585), (-0.34, 0.34)
RES, CLEARANCE, GAP = 0.05, 0.05, 1.1


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def gap_context(robot, gap=GAP):
    """6 x 6 m map: a wall along y = 0 (0.1 m thick) with a ``gap`` m opening at x = 0."""
    n = int(6.0 / RES)
    xs = -3.0 + (np.arange(n) + 0.5) * RES
    wall_y = np.abs(xs) < 0.05
    blocked = np.zeros((n, n), bool)
    blocked[np.ix_(np.abs(xs) > gap / 2, wall_y)] = True
    cm = BaseCostmap.from_blocked(blocked, np.array([-3.0, -3.0]), RES)
    return PlanningContext.build(robot, None, None, None, None, RES, CLEARANCE, costmap=cm)


def corridor_context(robot, width=1.1):
    """6 x 6 m map: a ``width`` m corridor along x in [-1, 2] m (walls 0.1 m thick) at y = 0."""
    n = int(6.0 / RES)
    xs = -3.0 + (np.arange(n) + 0.5) * RES
    blocked = np.zeros((n, n), bool)
    along = (xs > -1.0) & (xs < 2.0)
    for side in (-1, 1):
        blocked[np.ix_(along, np.abs(xs - side * (width / 2 + 0.05)) < 0.05)] = True
    cm = BaseCostmap.from_blocked(blocked, np.array([-3.0, -3.0]), RES)
    return PlanningContext.build(robot, None, None, None, None, RES, CLEARANCE, costmap=cm)


def box_hits(ctx, poses):
    """Brute force: blocked cells whose centre lies inside the base box at some pose."""
    xs, ys = ctx.costmap.cell_centres()
    ij = np.argwhere(ctx.costmap.blocked)
    pts = np.stack([xs[ij[:, 0]], ys[ij[:, 1]]], axis=1)
    hits = 0
    for x, y, th in poses:
        d = pts - [x, y]
        c, s = np.cos(th), np.sin(th)
        lx, ly = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
        hits += int(np.sum((lx > BOX_X[0]) & (lx < BOX_X[1]) & (ly > BOX_Y[0]) & (ly < BOX_Y[1])))
    return hits


def test_route_through_gap_keeps_footprint_off_the_wall(robot):
    ctx = gap_context(robot)
    search = LatticeSearch(ctx, SeedOptions(), clearance=CLEARANCE)
    start, goal = np.array([-1.6, -1.3, 0.0]), np.array([0.8, 1.4, 0.0])  # along the wall
    route = search.search(start, goal, max_expansions=1500)
    assert route is not None
    np.testing.assert_allclose(route[0], start)
    np.testing.assert_allclose(route[-1, :2], goal[:2], atol=1e-9)
    # every dense pose keeps the tight band's floor (the clearance, less the band)
    clr = footprint_clearance(ctx.costmap, robot.footprint_circles, route[1:])
    assert clr.min() >= search.hard - 1e-12 and search.hard == pytest.approx(0.4 * CLEARANCE)
    assert box_hits(ctx, route) == 0
    # it crossed the wall line inside the opening, facing across it (the 1.1 m gap leaves
    # the 0.8 m base 55° of obliquity within the band)
    k = int(np.flatnonzero(np.diff(np.sign(route[:, 1])) != 0)[0])
    assert abs(route[k, 0]) < GAP / 2 - 0.3
    assert abs(np.cos(route[k, 2])) < np.cos(np.radians(55))


def test_no_route_through_a_gap_narrower_than_the_base(robot):
    ctx = gap_context(robot, gap=0.7)  # the base is 0.68 m wide, 0.8 m with its circles
    search = LatticeSearch(ctx, SeedOptions(), clearance=CLEARANCE)
    route = search.search(np.array([-1.6, -1.3, 0.0]), np.array([0.8, 1.4, 0.0]), 300)
    assert route is None


def test_heading_free_sees_the_wall(robot):
    """Facing across the gap the footprint fits at its centre; facing along, it does not."""
    ctx = gap_context(robot)
    free = heading_free(ctx.costmap, robot.footprint_circles, 16, CLEARANCE)
    i, j = ctx.costmap.cell_of(np.array([[0.0, 0.0]]))[0]
    assert free[4, i, j] and free[12, i, j]  # ±90°
    assert not free[0, i, j] and not free[8, i, j]  # 0°, 180°


def test_route_backs_down_a_corridor_to_a_goal_facing_out(robot):
    """The goal faces the corridor's near end: the base turns in the room, then reverses in."""
    ctx = corridor_context(robot)
    search = LatticeSearch(ctx, SeedOptions(), clearance=CLEARANCE)
    start, goal = np.array([-2.2, -1.5, 0.5]), np.array([0.6, 0.0, np.pi])
    route = search.search(start, goal, max_expansions=1000)
    assert route is not None
    np.testing.assert_allclose(route[-1, :2], goal[:2], atol=1e-9)
    assert search.free(route[1:])
    assert box_hits(ctx, route) == 0
    inside = route[:, 0] > -0.5  # in the corridor: facing out (west), never turned round
    assert np.all(np.cos(route[inside, 2]) < -0.95)


def test_repair_target_is_a_pose_the_footprint_fits(robot):
    """A route vertex against the wall is skipped for the next one where the base fits."""
    ctx = gap_context(robot)
    search = LatticeSearch(ctx, SeedOptions(), clearance=CLEARANCE)
    verts = np.array([[-1.5, -1.0], [-0.9, -0.3], [0.0, -0.6], [0.0, 1.0], [0.5, 1.5]])
    assert not search.free(np.array([[-0.9, -0.3, np.arctan2(-0.3, 0.9)]]))
    k, pose = _repair_target(search, verts, 1, np.array([0.5, 1.5, 0.0]))
    assert k == 2
    np.testing.assert_allclose(pose[:2], verts[2])
    assert search.free(pose[None]) and box_hits(ctx, pose[None]) == 0


def two_gap_context(robot, tight=0.85, wide=1.4, wide_x=2.0):
    """The wall of :func:`gap_context` with a ``tight`` m opening at x = 0 and a ``wide`` one
    at x = ``wide_x``."""
    n = int(6.0 / RES)
    xs = -3.0 + (np.arange(n) + 0.5) * RES
    wall_y = np.abs(xs) < 0.05
    opening = (np.abs(xs) < tight / 2) | (np.abs(xs - wide_x) < wide / 2)
    blocked = np.zeros((n, n), bool)
    blocked[np.ix_(~opening, wall_y)] = True
    cm = BaseCostmap.from_blocked(blocked, np.array([-3.0, -3.0]), RES)
    return PlanningContext.build(robot, None, None, None, None, RES, CLEARANCE, costmap=cm)


def crossing(route):
    """x (m) where ``route`` (M, 3) first crosses the wall line y = 0."""
    return float(route[int(np.flatnonzero(np.diff(np.sign(route[:, 1])) != 0)[0]), 0])


def test_a_gap_that_leaves_less_than_the_clearance_is_passed_in_the_tight_band(robot):
    # 0.9 m: the 0.8 m footprint keeps at most 5 cm a side, less the cells' rounding
    ctx = gap_context(robot, gap=0.9)
    start, goal = np.array([-1.6, -1.3, 0.0]), np.array([0.8, 1.4, 0.0])
    strict = LatticeSearch(ctx, SeedOptions(tight_fraction=1.0), clearance=CLEARANCE)
    assert strict.search(start, goal, max_expansions=3000) is None
    search = LatticeSearch(ctx, SeedOptions(), clearance=CLEARANCE)
    route = search.search(start, goal, max_expansions=3000)
    assert route is not None
    clr = footprint_clearance(ctx.costmap, robot.footprint_circles, route[1:])
    assert clr.min() >= search.hard - 1e-12
    assert clr.min() < CLEARANCE  # it did enter the band
    assert box_hits(ctx, route) == 0  # and the base box touches no blocked cell
    assert abs(crossing(route)) < 0.45


def test_the_tight_band_is_used_only_where_no_wide_way_is(robot):
    # a wide opening 2 m to the side costs about 2 m more than the tight one straight ahead
    ctx = two_gap_context(robot)
    start, goal = np.array([0.0, -1.5, np.pi / 2]), np.array([0.0, 1.5, np.pi / 2])
    cheap = LatticeSearch(ctx, SeedOptions(tight_cost=0.2), clearance=CLEARANCE)
    assert abs(crossing(cheap.search(start, goal, max_expansions=4000))) < 0.45
    dear = LatticeSearch(ctx, SeedOptions(tight_cost=2.0), clearance=CLEARANCE)
    route = dear.search(start, goal, max_expansions=10000)
    assert abs(crossing(route) - 2.0) < 0.7
    clr = footprint_clearance(ctx.costmap, robot.footprint_circles, route[1:])
    assert clr.min() >= CLEARANCE - 1e-12


def test_seed_options_reject_a_band_outside_the_clearance():
    with pytest.raises(ValueError, match="tight_fraction"):
        SeedOptions(tight_fraction=1.5)
    with pytest.raises(ValueError, match="tight_fraction"):
        SeedOptions(tight_cost=-1.0)


def test_closed_set_keys_of_one_pose_and_of_many_agree(robot):
    """The per-pop key and the batched keys name the same lattice cells (negative
    coordinates and headings too), and different cells get different keys."""
    search = LatticeSearch(gap_context(robot), SeedOptions(), CLEARANCE)
    rng = np.random.default_rng(7)
    poses = np.c_[rng.uniform(-30, 30, (400, 2)), rng.uniform(-20, 20, 400)]
    fams = rng.integers(0, 2, 400)
    many = search._keys(poses, fams)
    assert many == [search._key(p, int(f)) for p, f in zip(poses, fams, strict=True)]
    o = search.opts
    cells = {
        (
            int(np.floor(p[0] / o.xy_resolution)),
            int(np.floor(p[1] / o.xy_resolution)),
            int(np.round(p[2] / (2 * np.pi / o.n_headings))) % o.n_headings,
            int(f),
        )
        for p, f in zip(poses, fams, strict=True)
    }
    assert len(set(many)) == len(cells)
