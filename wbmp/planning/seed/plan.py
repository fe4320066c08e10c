"""The 9-DoF seed: a base route resampled at the optimiser's knots, the arm tucked while
driving and unfolding towards the goal configuration over the last part of the route
(:func:`plan_seed`, :func:`plan_seed_split`)."""

from __future__ import annotations

import numpy as np

from wbmp.planning.core.context import PlanningContext
from wbmp.planning.seed.base_route import base_route
from wbmp.planning.seed.knots import (
    knots_for,
    piece_knots,
    piecewise_knots,
    route_length,
    route_pieces,
)
from wbmp.planning.seed.lattice import SeedOptions


def resample_route(route, n_knots: int, rot_weight: float = 0.3) -> tuple[np.ndarray, np.ndarray]:
    """Knots (n_knots, 3) spaced evenly in (arc length + rot_weight·|Δθ|) along ``route``.

    Returns the knots and their normalised route parameter (n_knots,) in [0, 1].
    """
    route = np.asarray(route, float).copy()
    route[:, 2] = np.unwrap(route[:, 2])
    d = np.diff(route, axis=0)
    seg = np.hypot(d[:, 0], d[:, 1]) + rot_weight * np.abs(d[:, 2])
    s = np.r_[0.0, np.cumsum(seg)]
    if s[-1] < 1e-9:
        return np.repeat(route[:1], n_knots, axis=0), np.linspace(0, 1, n_knots)
    t = np.linspace(0, s[-1], n_knots)
    knots = np.stack([np.interp(t, s, route[:, i]) for i in range(3)], axis=1)
    return knots, t / s[-1]


#: fraction of the knots over which an unfolded start arm tucks (:func:`build_seed`), and the
#: largest joint difference (rad) from the tucked posture that counts as tucked
TUCK_FRACTION, TUCKED = 0.2, 0.3


def _ramp(n: int, k0: int, k1: int) -> np.ndarray:
    """Weights (n,): 0 up to knot ``k0``, 1 from ``k1``, a smooth (cosine) rise between."""
    w = np.clip((np.arange(n) - k0) / max(1, k1 - k0), 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * w)


def build_seed(base_knots, q_start, q_goal, unfold_fraction: float, tuck=None) -> np.ndarray:
    """A 9-DoF seed (N, 9): base knots, arm from the start posture to the goal's.

    The arm holds its start posture until ``1 - unfold_fraction`` of the knots,
    then moves to the goal arm configuration. ``tuck`` (6,) or None: a start arm
    farther than :data:`TUCKED` rad from this posture (a replan that stopped while
    the arm was unfolding) first moves to it over :data:`TUCK_FRACTION` of the knots
    and drives tucked, as a first plan does.
    """
    n = len(base_knots)
    k0 = int(np.floor((1.0 - unfold_fraction) * (n - 1)))
    a0, a1 = np.asarray(q_start[3:], float), np.asarray(q_goal[3:], float)
    w = _ramp(n, k0, n - 1)[:, None]
    if tuck is not None and np.abs(a0 - np.asarray(tuck, float)).max() > TUCKED:
        kt = min(k0, max(1, int(np.ceil(TUCK_FRACTION * (n - 1)))))
        held = a0 + _ramp(n, 0, kt)[:, None] * (np.asarray(tuck, float) - a0)
        arm = held + w * (a1 - held[k0])
    else:
        arm = a0 + w * (a1 - a0)
    Q = np.hstack([base_knots, arm])
    Q[0] = q_start
    return Q


#: the last base route computed (key: context, start, goal, clearance)
_ROUTES: dict = {}

#: whole-body window at the end of a long drive (m of route, turns weighted), and the route
#: length from which a drive is split into a base-only part and that window
WINDOW = 5.0
LONG_ROUTE = 8.0
#: knot spacing of the base-only part of a long drive: straights and turns, arcs (m)
PREFIX_SPACING, PREFIX_ARC_SPACING = 0.5, 0.1


def plan_seed(
    ctx: PlanningContext,
    q_start,
    q_goal,
    n_knots: int | None,
    opts: SeedOptions | None = None,
):
    """Seed path (N, 9) from ``q_start`` to ``q_goal``, or None when no route exists.

    ``n_knots`` None: N from the route length and the arm travel
    (:func:`wbmp.planning.seed.knots.knots_for`). The searches are bounded by counts
    (``opts.max_expansions``), never by a clock.
    """
    _, seed = plan_seed_split(ctx, q_start, q_goal, n_knots, opts, split=False)
    return seed


def plan_seed_split(
    ctx: PlanningContext,
    q_start,
    q_goal,
    n_knots: int | None,
    opts: SeedOptions | None = None,
    split: bool = True,
    budget=None,
):
    """``(prefix, seed)``: a long drive split into a base-only part and a whole-body window.

    When ``split`` and the route is longer than :data:`LONG_ROUTE` (and ``n_knots`` is
    None), ``prefix`` (P, 9) holds the route's first part as knots (one at every turn
    and leg end, legs cut every :data:`PREFIX_SPACING` m; the arm in its start
    posture) — exact differential-drive motion, already clear of the map for the
    base footprint — and ``seed`` is the optimiser's seed over the last
    :data:`WINDOW` m, starting where ``prefix`` ends. Otherwise ``prefix`` is None
    and ``seed`` covers the whole route. ``(None, None)`` when no route exists (or
    none was found within the request's ``budget``, an
    :class:`~wbmp.planning.core.budget.CountBudget`, see
    :func:`~wbmp.planning.seed.base_route.base_route`).
    """
    opts = opts or SeedOptions()
    goal_base = q_goal[:3].copy()
    goal_base[2] = q_start[2] + np.angle(np.exp(1j * (goal_base[2] - q_start[2])))
    bound = (opts.max_expansions, opts.n_headings)  # a wider search is another search
    key = (id(ctx), q_start[:3].tobytes(), goal_base.tobytes(), ctx.clearance, bound)
    hit = _ROUTES.get(key)
    if hit is None or hit[0] is not ctx:  # the same drive, seeded again for another unfolding
        _ROUTES.clear()
        _ROUTES[key] = (ctx, base_route(ctx, q_start[:3], goal_base, opts, budget=budget))
    route = _ROUTES[key][1]
    if route is None:
        if budget is not None and budget.exhausted:
            _ROUTES.clear()  # not found within this request's budget: another may find it
        return None, None
    prefix = None
    if split and n_knots is None and route_length(route) > LONG_ROUTE:
        i = _split_index(route, WINDOW)
        if i is not None:
            prefix = _prefix_knots(route[: i + 1], q_start)
            q_start = prefix[-1]
            route = route[i:]
    if n_knots is None:
        n_knots = knots_for(route, np.abs(q_goal[3:] - q_start[3:]).max())
    knots = piecewise_knots(route, n_knots)
    if knots is None:
        knots, _ = resample_route(route, n_knots)
    knots[0] = q_start[:3]
    q_goal = q_goal.copy()
    q_goal[2] = knots[-1, 2]
    tuck = ctx.robot.home(np.zeros(3))[3:]
    return prefix, build_seed(knots, q_start, q_goal, opts.unfold_fraction, tuck=tuck)


def _split_index(route, window):
    """Index of the route pose ``window`` m (turns weighted) before its end, on a straight
    leg (the split then joins two straight pieces), or None."""
    d = np.diff(route, axis=0)
    seg = np.hypot(d[:, 0], d[:, 1]) + 0.3 * np.abs(d[:, 2])
    rest = np.cumsum(seg[::-1])[::-1]  # route length from pose i to the end
    straight = (np.abs(d[:, 2]) < 1e-9) & (np.hypot(d[:, 0], d[:, 1]) > 1e-9)
    ok = np.flatnonzero(straight[1:] & straight[:-1] & (rest[1:] <= window)) + 1
    return int(ok[0]) if ok.size else None


def _prefix_knots(route, q_start) -> np.ndarray:
    """Knots (P, 9) of a base-only route with the arm held in its start posture.

    A knot at every piece boundary (turn, straight, arc), straights and turns cut
    every :data:`PREFIX_SPACING` m and arcs every :data:`PREFIX_ARC_SPACING` m: the
    timing stage's path through the knots smooths the curvature jump where an arc
    meets a turn in place or a straight over the adjacent interval, and over a whole
    0.5 m arc of the lattice that left 6 cm of sideways slip (dyn_1_014).
    """

    r = np.asarray(route, float).copy()
    r[:, 2] = np.unwrap(r[:, 2])
    out = [r[:1]]
    for a, b in route_pieces(r):
        seg = r[a : b + 1]
        dd = np.diff(seg, axis=0)
        arc = np.hypot(dd[:, 0], dd[:, 1]).sum() > 1e-9 and np.abs(dd[:, 2]).sum() > 1e-9
        spacing = PREFIX_ARC_SPACING if arc else PREFIX_SPACING
        out.append(piece_knots(seg, max(1, int(np.ceil(route_length(seg) / spacing)))))
    base = np.vstack(out)
    base[0] = q_start[:3]
    return np.hstack([base, np.repeat(np.asarray(q_start, float)[None, 3:], len(base), axis=0)])
