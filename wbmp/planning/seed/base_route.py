"""The base route of a seed: the 2-D route followed where it fits, a lattice search where
it does not (:func:`base_route`)."""

from __future__ import annotations

import logging
from dataclasses import replace

import numpy as np

from wbmp.planning.core.context import PlanningContext
from wbmp.planning.seed.lattice import LatticeSearch, SeedOptions
from wbmp.planning.seed.route import route_poses

log = logging.getLogger("wbmp")


#: expansions of a local repair search (a whole-route search gets ``max_expansions``)
REPAIR_EXPANSIONS = 1000
#: heading bins of the last-resort whole-route search
FINE_HEADINGS = 32


def base_route(
    ctx: PlanningContext, start, goal, opts: SeedOptions, max_repairs: int = 2, deadline=None
):
    """Dense base poses (M, 3) from ``start`` to ``goal``, or None when no route exists.

    Follows the 2-D route (:func:`wbmp.planning.seed.route.route_poses`); where the
    footprint does not fit a leg or a turn, a hybrid-A* search runs from the last
    pose that fits to the first route vertex after the failure where the footprint
    fits (heading along the next leg, else the last; :func:`_repair_target`), and
    route following resumes there. A whole-route hybrid-A* search is the
    last resort (again with :data:`FINE_HEADINGS` heading bins if it fails). Every
    search stops at ``deadline`` (``time.perf_counter()``).
    """
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    search = LatticeSearch(ctx, opts, clearance=ctx.clearance)
    pieces, here = [], start
    for _ in range(max_repairs + 1):
        poses, verts, failed = route_poses(ctx, here, goal, ctx.clearance)
        if poses is None:
            return None
        if failed is None:
            pieces.append(poses[1:])
            return np.vstack([start[None], *pieces])
        pieces.append(poses[1:])
        here = poses[-1]
        k, target = _repair_target(search, verts, min(failed + 1, len(verts) - 1), goal)
        target[2] = _unwrap_near(target[2], here[2])
        local = search.search(here, target, REPAIR_EXPANSIONS, deadline)
        if local is None:
            break
        pieces.append(local[1:])
        here = local[-1]
        if k == len(verts) - 1:
            return np.vstack([start[None], *pieces])
    log.debug("route repair failed; hybrid-A* over the whole route")
    route = search.search(start, goal, deadline=deadline)
    if route is None and opts.n_headings < FINE_HEADINGS:
        # a gap the base passes at one heading only may lie between the lattice's headings
        log.debug("hybrid-A* over the whole route with %d headings", FINE_HEADINGS)
        fine = replace(opts, n_headings=FINE_HEADINGS)
        route = LatticeSearch(ctx, fine, clearance=ctx.clearance).search(
            start, goal, deadline=deadline
        )
    return route


def _repair_target(search, verts, k, goal):
    """``(vertex index, pose)``: where a repair search from the vertex before ``k`` ends.

    The first route vertex from ``k`` on where the footprint fits heading along the
    next leg (or, failing that, along the leg into it); the goal at the last vertex.
    """
    last = len(verts) - 1
    for i in range(k, last):
        for a, b in ((i, i + 1), (i - 1, i)):
            d = verts[b] - verts[a]
            pose = np.r_[verts[i], np.arctan2(d[1], d[0])]
            if a >= 0 and search.free(pose[None]):
                return i, pose
    return last, np.array(goal, float)


def _unwrap_near(th, ref):
    return ref + np.angle(np.exp(1j * (th - ref)))
