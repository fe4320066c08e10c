"""The optimiser's seed of a replan: the rest of the old motion, repaired where the map changed.

A new obstacle usually blocks a short stretch of the old path. The seed keeps the
old path before and after that stretch and replaces only the stretch (widened by
:data:`MARGIN` m of path on each side) with a base route around the obstacle
(:func:`wbmp.planning.seed.base_route.base_route` between the two ends: the 2-D route
followed by a differential drive, a short hybrid-A* search only where the
footprint does not fit). The arm keeps the old motion's postures outside the
stretch and blends between its end postures inside it. The result is resampled
evenly in path length (base metres, turns and arm travel weighted as the knot
counts of :mod:`wbmp.planning.seed.knots`) to the usual knot counts, so the
compiled optimiser is reused. Searching only the stretch instead of the whole
route is what makes the warm start cheaper than a new plan.
"""

from __future__ import annotations

import logging

import numpy as np

from wbmp.perception.costmap import footprint_clearance
from wbmp.planning.core.budget import CountBudget
from wbmp.planning.seed.base_route import base_route
from wbmp.planning.seed.knots import knots_for
from wbmp.planning.seed.lattice import SeedOptions

log = logging.getLogger("wbmp")

#: depth (m) in the map from which a row of the old path is blocked (as the run's trigger:
#: the rest of the old path only grazes the map through Kinect noise, the optimiser fixes that)
BLOCKED_DEPTH = 0.025
#: path length (m) kept clear of the blocked stretch on each side of the detour
MARGIN = 0.6
#: lattice expansions of a repair's whole-stretch search (a count, not a time, so that the
#: same replan gives the same seed on any machine; about the 0.5 s the repair had before, at
#: 0.2-0.3 ms of CPU a pop; a failed repair falls back to a new seed)
REPAIR_SEARCH_EXPANSIONS = 2500
#: lattice pops of all of a repair's searches together (its local repairs, the whole-stretch
#: search and its finer-heading retry): a failed repair falls back to new goal candidates,
#: which then still have the rest of the request's budget. The repairs that gave a seed in
#: ``wbmp bench --dynamic problems/bench_dynamic`` and problems/dynamic took at most 1266 pops
#: (dyn_1_014: a local repair that failed, then the whole stretch)
REPAIR_REQUEST_EXPANSIONS = 2500
#: metres of path per rad of turning and per rad of the largest arm joint's travel
TURN_WEIGHT, ARM_WEIGHT = 0.3, 2.0


def path_length(Q) -> np.ndarray:
    """Cumulative weighted path length (K,) of configurations Q (K, 9), m."""
    d = np.diff(np.asarray(Q, float), axis=0)
    seg = (
        np.hypot(d[:, 0], d[:, 1])
        + TURN_WEIGHT * np.abs(d[:, 2])
        + ARM_WEIGHT * np.abs(d[:, 3:]).max(axis=1)
    )
    return np.r_[0.0, np.cumsum(seg)]


def resample(Q, n: int) -> np.ndarray:
    """``n`` rows (n, 9) evenly spaced in :func:`path_length` along Q (K, 9), ends kept."""
    Q = np.asarray(Q, float)
    s = path_length(Q)
    if s[-1] <= 1e-9:
        return np.repeat(Q[:1], n, axis=0)
    u = np.linspace(0.0, s[-1], n)
    out = np.column_stack([np.interp(u, s, Q[:, j]) for j in range(Q.shape[1])])
    out[0], out[-1] = Q[0], Q[-1]
    return out


def blocked_rows(ctx, Q, depth: float = BLOCKED_DEPTH) -> np.ndarray:
    """Bool (K,): rows of Q (K, 9) whose footprint (costmap) or spheres (SDF) are more than
    ``depth`` m inside the map."""
    base = footprint_clearance(ctx.costmap, ctx.robot.footprint_circles, Q[:, :3])
    C = ctx.kin.sphere_centres_batch(Q)
    radii = np.asarray(ctx.robot.sphere_radii, float)
    arm = (ctx.sdf.query(C.reshape(-1, 3)).reshape(C.shape[:2]) - radii).min(axis=1)
    return np.minimum(base, arm) < -depth


def repair(
    ctx, rest_q, margin: float = MARGIN, expansions: int = REPAIR_SEARCH_EXPANSIONS, budget=None
):
    """The rest of the old motion ``rest_q`` (K, 9) with its blocked stretch replaced.

    ``budget``: the request's :class:`~wbmp.planning.core.budget.CountBudget` (the
    stretch's searches take from it), or None.

    Returns
    -------
    ndarray (M, 9) or None
        Dense configurations from ``rest_q[0]`` to ``rest_q[-1]``; None when no base
        route joins the two ends of the stretch within ``expansions`` lattice pops a
        search and :data:`REPAIR_REQUEST_EXPANSIONS` (at most what ``budget`` has left)
        for all of them.
    """
    Q = np.asarray(rest_q, float)
    bad = np.flatnonzero(blocked_rows(ctx, Q))
    if bad.size == 0:
        return Q
    s = path_length(Q)
    a = int(np.searchsorted(s, s[bad[0]] - margin, side="right") - 1)
    b = int(np.searchsorted(s, s[bad[-1]] + margin, side="left"))
    a, b = max(a, 0), min(b, len(Q) - 1)
    opts = SeedOptions(max_expansions=int(expansions))
    cap = REPAIR_REQUEST_EXPANSIONS if budget is None else budget.grant(REPAIR_REQUEST_EXPANSIONS)
    own = CountBudget(cap)
    route = base_route(ctx, Q[a, :3], Q[b, :3], opts, budget=own) if cap > 0 else None
    if budget is not None:
        budget.spend(own.spent)
    if route is None or len(route) < 2:
        # a seed along the 2-D route alone (headings along it, the footprint not fitted)
        # made IPOPT fail after 100+ iterations in 3 of 4 such replans: leave it to the planner
        log.debug("replan seed: no base route around the stretch %d..%d", a, b)
        return None
    w = np.linspace(0.0, 1.0, len(route))[:, None]
    arm = (1.0 - w) * Q[a, 3:] + w * Q[b, 3:]
    detour = np.hstack([route, arm])
    detour[:, 2] = Q[a, 2] + np.unwrap(detour[:, 2] - Q[a, 2])
    tail = Q[b + 1 :].copy()
    if len(tail):
        tail[:, 2] += detour[-1, 2] - Q[b, 2]  # same heading, unwrapped next to the detour
    return np.vstack([Q[:a], detour, tail])


def seed_from_rest(rest_q, n_knots: int | None = None):
    """A seed function ``f(ctx, budget=None) -> (N, 9) or None`` for
    :class:`wbmp.planning.replan.WarmStart` (``budget``: the request's
    :class:`~wbmp.planning.core.budget.CountBudget`).

    ``n_knots`` None: the knot count of the repaired path's length
    (:func:`wbmp.planning.seed.knots.knots_for`).
    """
    rest_q = np.asarray(rest_q, float)

    def seed(ctx, budget=None):
        path = repair(ctx, rest_q, budget=budget)
        if path is None:
            return None
        n = n_knots or knots_for(path[:, :3], np.abs(path[-1, 3:] - path[0, 3:]).max())
        return resample(path, int(n))

    return seed
