"""The base route of a seed: the 2-D route followed where it fits, a lattice search where
it does not (:func:`base_route`).

Route following (:func:`route_poses`): the obstacle-aware 2-D route (Dijkstra over the
cells where the base's inscribed circle fits, :meth:`PlanningContext.route`) is shortened into a
polyline whose straight legs the footprint clears (greedy string pulling,
checked with the footprint circles against the base costmap). A differential
drive follows such a polyline exactly: turn in place at each vertex, drive
straight along each leg. Cost grows with the route (its cells and its legs),
not with the map.

Where a leg or a turn does not fit (a doorway entered at an angle, no room to
turn), :func:`route_poses` reports the failing vertex and :func:`base_route` falls
back to the hybrid-A* lattice search there, so manoeuvres are searched only where
needed.
"""

from __future__ import annotations

import logging
from dataclasses import replace

import numpy as np

from wbmp.perception.costmap import footprint_clearance
from wbmp.planning.core.budget import CountBudget
from wbmp.planning.core.context import PlanningContext
from wbmp.planning.seed.lattice import LatticeSearch, SeedOptions

log = logging.getLogger("wbmp")


#: spacing of the route points tried as polyline vertices, m
VERTEX_SPACING = 0.2
#: spacing of footprint checks along a leg, m, and of headings in a turn, rad
CHECK_STEP = 0.05
TURN_STEP = 0.1


def _leg(a, b, heading, step=CHECK_STEP):
    """Poses (n, 3) from ``a`` to ``b`` (xy) at a fixed heading (excluding ``a``)."""
    n = max(1, int(np.ceil(np.hypot(*(b - a)) / step)))
    t = np.linspace(0, 1, n + 1)[1:, None]
    xy = a + t * (b - a)
    return np.hstack([xy, np.full((n, 1), heading)])


def _turn(xy, th0, th1, step=TURN_STEP):
    """Poses (n, 3) turning in place at ``xy`` from ``th0`` to ``th1`` (excluding ``th0``)."""
    n = max(1, int(np.ceil(abs(th1 - th0) / step)))
    th = th0 + (th1 - th0) * np.linspace(0, 1, n + 1)[1:]
    return np.hstack([np.repeat(np.asarray(xy, float)[None], n, axis=0), th[:, None]])


def _wrap_to(th, ref):
    """``th`` shifted by 2πk to lie within π of ``ref``."""
    return ref + np.angle(np.exp(1j * (th - ref)))


class RouteFollower:
    """Polyline base routes along a context's 2-D route.

    Parameters
    ----------
    ctx : PlanningContext
    clearance : float
        Footprint clearance required, m.
    """

    def __init__(self, ctx, clearance: float):
        self.ctx, self.clearance = ctx, float(clearance)
        self.circles = ctx.robot.footprint_circles

    def clear(self, poses) -> np.ndarray:
        """Footprint clearance (P,) of poses (P, 3), m."""
        return footprint_clearance(self.ctx.costmap, self.circles, poses)

    def free(self, poses) -> bool:
        return bool(len(poses) == 0 or self.clear(poses).min() >= self.clearance)

    def vertices(self, start_xy, goal_xy, points):
        """Greedy string pulling: polyline (V, 2) from ``start_xy`` to ``goal_xy`` via ``points``.

        From each vertex the farthest later route point whose straight leg the
        footprint (heading along the leg) clears is the next vertex; a leg to the
        next route point that does not clear is kept anyway (the pose check of
        :meth:`poses` then reports it).
        """
        pts = np.vstack([start_xy, points, goal_xy])
        out, i, last = [pts[0]], 0, len(pts) - 1
        while i < last:
            j = self._farthest(pts, i)
            out.append(pts[j])
            i = j
        return np.array(out)

    def _farthest(self, pts, i) -> int:
        last = len(pts) - 1

        def ok(j):
            d = pts[j] - pts[i]
            return self.free(_leg(pts[i], pts[j], float(np.arctan2(d[1], d[0]))))

        if ok(last):
            return last
        lo, hi = i + 1, last  # ok(lo) assumed, ok(hi) false: bisect the boundary
        if not ok(lo):
            return lo
        while hi - lo > 1:
            mid = (lo + hi) // 2
            lo, hi = (mid, hi) if ok(mid) else (lo, mid)
        return lo

    def poses(self, start, goal, verts):
        """Dense poses (M, 3) along the polyline and the index of the first vertex that fails.

        Turn in place at the start to the first leg, drive, turn at each vertex,
        and at the goal turn to its heading. A short first or last leg (< 1 m)
        is driven backwards when that saves turning. Returns ``(poses, None)``
        when everything clears, else ``(poses up to the failure, vertex index)``.
        """
        th = float(start[2])
        out = [np.asarray(start, float)[None]]
        n = len(verts) - 1
        for k in range(n):
            a, b = verts[k], verts[k + 1]
            d = b - a
            if np.hypot(*d) < 1e-9:
                continue
            head = float(np.arctan2(d[1], d[0]))
            short = np.hypot(*d) < 1.0 and k in (0, n - 1)
            if short:
                ref = th if k == 0 else float(goal[2])
                if abs(np.angle(np.exp(1j * (head - ref)))) > np.pi / 2:
                    head += np.pi  # drive backwards
            head = _wrap_to(head, th)
            turn = _turn(a, th, head)
            leg = _leg(a, b, head)
            if not (self.free(turn) and self.free(leg)):
                return np.vstack(out), k
            out += [turn, leg]
            th = head
        last = _turn(verts[-1], th, _wrap_to(float(goal[2]), th))
        if not self.free(last):
            return np.vstack(out), n
        out.append(last)
        return np.vstack(out), None


def route_poses(ctx, start, goal, clearance: float):
    """Base route (M, 3) from ``start`` to ``goal`` (x, y, θ) along the 2-D route, or None.

    Returns
    -------
    (poses, verts, failed) : the dense poses (None when there is no 2-D route),
        the polyline vertices (V, 2), and the index of the vertex where the
        footprint did not fit (None when the whole route fits).
    """
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    cells = ctx.route(ctx.footprint_centre(start), ctx.footprint_centre(goal))
    if cells is None:
        return None, None, None
    k = max(1, int(round(VERTEX_SPACING / ctx.costmap.resolution)))
    pts = cells[k:-k:k] if len(cells) > 2 * k else np.zeros((0, 2))
    follower = RouteFollower(ctx, clearance)
    verts = follower.vertices(start[:2], goal[:2], pts)
    poses, failed = follower.poses(start, goal, verts)
    return poses, verts, failed


#: expansions of a local repair search (a whole-route search gets ``max_expansions``)
REPAIR_EXPANSIONS = 1000
#: heading bins of the last-resort whole-route search
FINE_HEADINGS = 32


def base_route(
    ctx: PlanningContext,
    start,
    goal,
    opts: SeedOptions,
    max_repairs: int = 2,
    budget: CountBudget | None = None,
):
    """Dense base poses (M, 3) from ``start`` to ``goal``, or None when no route exists.

    Follows the 2-D route (:func:`route_poses`); where the
    footprint does not fit a leg or a turn, a hybrid-A* search runs from the last
    pose that fits to the first route vertex after the failure where the footprint
    fits (heading along the next leg, else the last; :func:`_repair_target`), and
    route following resumes there. A whole-route hybrid-A* search is the
    last resort (again with :data:`FINE_HEADINGS` heading bins if it fails). Every
    search is bounded by a count of expansions (no clock decides the route), and all
    of them together by the request's ``budget`` (None: ``opts.request_expansions``
    for this route alone).
    """
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    if budget is None:
        budget = CountBudget(opts.request_expansions)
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
        local = search.search(here, target, REPAIR_EXPANSIONS, budget=budget)
        if local is None:
            break
        pieces.append(local[1:])
        here = local[-1]
        if k == len(verts) - 1:
            return np.vstack([start[None], *pieces])
    log.debug("route repair failed; hybrid-A* over the whole route")
    route = search.search(start, goal, budget=budget)
    if route is None and opts.n_headings < FINE_HEADINGS and not budget.exhausted:
        # a gap the base passes at one heading only may lie between the lattice's headings
        log.debug("hybrid-A* over the whole route with %d headings", FINE_HEADINGS)
        fine = replace(opts, n_headings=FINE_HEADINGS)
        route = LatticeSearch(ctx, fine, clearance=ctx.clearance).search(start, goal, budget=budget)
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
