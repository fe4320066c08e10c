"""Why no base route exists: the narrowest passage, or no free pose near the target.

The base can pass where its inscribed circle (radius ``r``) fits: cells of the
base costmap with distance > r (:func:`wbmp.perception.costmap.free_components`).
When start and target lie in different components, the best any route can do is
the *maximin* (bottleneck) clearance: the largest ``d`` for which cells with
distance > ``d`` still connect them. It is found by bisection on ``d`` with one
connected-component labelling per step; the passage is the cell of least
distance on the shortest route through the cells wider than the bracket's lower
end, and its width is twice that distance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from wbmp.planning.core.context import INSCRIBED_RADIUS
from wbmp.planning.core.grid_graph import free_cell_graph, route_cells


@dataclass(frozen=True)
class Passage:
    """The narrowest passage on the best route between two places.

    Attributes
    ----------
    xy : ndarray (2,)
        Its centre, world m.
    width : float
        Free width there (twice the distance to the nearest obstacle), m.
    needed : float
        Width the base needs (inscribed circle plus clearance), m.
    """

    xy: np.ndarray
    width: float
    needed: float

    def describe(self) -> str:
        x, y = self.xy
        return (
            f"the passage at ({x:.2f}, {y:.2f}) is {self.width:.2f} m wide; "
            f"the base needs {self.needed:.2f} m"
        )


def _connected(dist, r, a, b) -> tuple[bool, np.ndarray, int, int]:
    labels, _ = ndimage.label(dist > r)
    la, lb = labels[a], labels[b]
    return bool(la and la == lb), labels, int(la), int(lb)


def narrowest_passage(costmap, a_xy, b_xy, radius: float) -> Passage | None:
    """The bottleneck between world points ``a_xy`` and ``b_xy`` (2,), or None.

    None when the points are connected at ``radius`` (nothing blocks), when a
    point itself lies in an obstacle, or when no route exists at any width.
    """
    dist = costmap.dist
    a = tuple(costmap.cell_of(np.asarray(a_xy, float)[None])[0])
    b = tuple(costmap.cell_of(np.asarray(b_xy, float)[None])[0])
    if min(dist[a], dist[b]) <= 0 or _connected(dist, radius, a, b)[0]:
        return None
    lo, hi = 0.0, float(radius)  # connected at lo (checked below), not at hi
    if not _connected(dist, lo, a, b)[0]:
        return None
    while hi - lo > 0.25 * costmap.resolution:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _connected(dist, mid, a, b)[0] else (lo, mid)
    path = _route_cells(dist > lo, costmap.resolution, a, b)
    k = path[np.argmin(dist[path[:, 0], path[:, 1]])]
    xs, ys = costmap.cell_centres()
    return Passage(np.array([xs[k[0]], ys[k[1]]]), 2.0 * float(dist[k[0], k[1]]), 2.0 * radius)


def _route_cells(free, res, a, b) -> np.ndarray:
    """Cells (K, 2) of the shortest 8-connected route from cell ``a`` to ``b`` over ``free``."""

    return route_cells(*free_cell_graph(free, res), a, b)


def unreachable_reason(ctx, q_start, target_xy, reach: float) -> str | None:
    """Why the base cannot get within ``reach`` m of ``target_xy`` from ``q_start``, or None.

    Parameters
    ----------
    ctx : PlanningContext
    q_start : (9,) start configuration
    target_xy : (2,) world point (tool target or goal base position), m
    reach : float
        Horizontal distance from the footprint centre within which the target
        is reachable, m (0 for a base goal).
    """
    cm = ctx.costmap
    comp = ctx.component(q_start[:3])
    if comp == 0:
        return None  # the start itself is tight: let the search decide
    xs, ys = cm.cell_centres()
    p = np.asarray(target_xy, float)
    d2 = (xs[:, None] - p[0]) ** 2 + (ys[None, :] - p[1]) ** 2
    near = d2 <= max(reach, cm.resolution) ** 2
    free = ctx.labels > 0
    if np.any(near & (ctx.labels == comp)):
        return None
    radius = INSCRIBED_RADIUS + 0.5 * ctx.clearance
    if not np.any(near & free):
        where = f"({p[0]:.2f}, {p[1]:.2f})"
        if not free.any():
            return f"no free base pose in the map (the base needs {2 * radius:.2f} m of width)"
        gap = float(np.sqrt(d2[free].min()))
        return (
            f"no free base pose within reach ({reach:.2f} m) of the target at {where}: "
            f"the nearest pose where the base fits is {gap:.2f} m from it"
        )
    # the nearest reachable-area cell in another component: what separates it from the start
    cand = np.argwhere(near & free)
    best = cand[np.argmin(d2[near & free])]
    goal_xy = np.array([xs[best[0]], ys[best[1]]])
    passage = narrowest_passage(cm, ctx.footprint_centre(q_start[:3]), goal_xy, radius)
    if passage is None:
        return "no free base position within reach of the target is connected to the start"
    return f"the base cannot reach the target: {passage.describe()}"
