"""Base seed: the 2-D route followed where it fits, a lattice search where it does not.

:func:`base_route` follows the obstacle-aware 2-D route as a turn-and-drive
polyline (:mod:`wbmp.planning.seed.route`) and repairs the places where the
footprint does not fit with a local search. The search is a hybrid-A*
(Dolgov et al. 2008) on the base costmap: forward and backward arcs and
straights of fixed length, and turns in place, each checked with the footprint
circles against the 2-D distance field (a few nodes expanded at a time, their
checks in one call); the closed set is a coarse (x, y, θ) lattice, rooted also
at the nearest lattice heading so that axis-aligned passages are open to it.
The heuristic is the obstacle-aware 2-D distance to the goal (Dijkstra on the
free cells) raised to a heading-aware cost-to-go over (cell, heading) states
where the footprint fits (:mod:`wbmp.planning.seed.heading_field`), so the
search does not flood the space in front of a gap it cannot turn into. The
search ends with an analytic rotate–drive–rotate connection to the exact goal
pose, tried near the goal and, from nodes facing towards or away from it,
within :data:`SHOT_RADIUS`. Every pose returned but the start is checked with
:func:`~wbmp.planning.core.costmap.footprint_clearance`.

The resulting base route is resampled at the optimiser's knots; the arm stays
tucked while driving and unfolds towards the goal configuration over the last
part of the route.
"""

from __future__ import annotations

import heapq
import logging
import time
from dataclasses import dataclass, replace

import numpy as np

from wbmp.planning.core.context import FOOTPRINT_CENTRE_X, PlanningContext
from wbmp.planning.core.costmap import footprint_clearance
from wbmp.planning.seed.heading_field import COARSEN, MAX_STATES, HeadingField
from wbmp.planning.seed.knots import knots_for, piecewise_knots, route_length
from wbmp.planning.seed.route import route_poses

log = logging.getLogger("wbmp")

#: added to the geodesic of states from which the heading-aware field finds no way, m
NO_WAY_PENALTY = 20.0
#: cost added to the search's root at the start's own heading when the root turned to the
#: nearest lattice heading clears the map (see LatticeSearch._roots), m
UNSNAPPED_COST = 1.0
#: start-goal distance below which both roots start level (a manoeuvre on the spot, where
#: the start's own headings are the likelier fit), m
SHORT_SEARCH = 1.0
#: nodes taken off the heap and expanded together (their footprint checks in one call)
BATCH = 4
#: heap pops of a first search with the 2-D geodesic alone, before the heading-aware
#: field is built for a context (most repairs end within them)
LAZY_FIELD = 64
#: distance to the goal within which the best node of each batch tries the analytic
#: rotate-drive-rotate connection, m (a corridor is entered at one heading only)
SHOT_RADIUS = 2.0


@dataclass(frozen=True)
class SeedOptions:
    """Options of the lattice search.

    Attributes
    ----------
    step : float
        Arc length of a driving primitive, m.
    n_headings : int
        Heading bins of the lattice (turn-in-place step = 2π / n_headings).
    xy_resolution : float
        Lattice cell of the closed set, m.
    sample : float
        Spacing of collision checks along a primitive, m (or rad × 0.3 m).
    reverse_cost, turn_cost : float
        Cost multiplier of backward driving; cost per rad of turning in place (m/rad).
    max_expansions : int
        Search budget, heap pops (a whole-route search; a repair gets
        :data:`REPAIR_EXPANSIONS`). At about 0.2 ms a pop the search gives up within
        about 0.5 s; the routes found in the dynamic benchmark's replans took at most
        about 1000.
    goal_radius, goal_heading : float
        Distance (m) and heading difference (rad) from which the analytic
        connection to the goal is tried.
    unfold_fraction : float
        Fraction of the knots over which the arm unfolds at the end.
    heading_heuristic : bool
        Guide the search with the heading-aware cost-to-go
        (:class:`wbmp.planning.seed.heading_field.HeadingField`) as well as the
        2-D geodesic.
    """

    step: float = 0.25
    n_headings: int = 16
    xy_resolution: float = 0.1
    sample: float = 0.06
    reverse_cost: float = 2.5
    turn_cost: float = 0.35
    max_expansions: int = 2500
    goal_radius: float = 0.6
    goal_heading: float = 1.0
    unfold_fraction: float = 0.4
    heading_heuristic: bool = True

    def __post_init__(self):
        if self.step <= 0 or self.n_headings < 4 or self.xy_resolution <= 0:
            raise ValueError("SeedOptions: step, n_headings, xy_resolution must be positive")


def _arc(pose, length, dtheta, n):
    """Poses (n, 3) along an arc from ``pose`` of signed ``length`` and heading change."""
    t = np.linspace(0, 1, n + 1)[1:]
    x, y, th = pose
    ths = th + dtheta * t
    if abs(dtheta) < 1e-9:
        xs, ys = x + length * t * np.cos(th), y + length * t * np.sin(th)
    else:
        r = length / dtheta
        xs = x + r * (np.sin(ths) - np.sin(th))
        ys = y - r * (np.cos(ths) - np.cos(th))
    return np.stack([xs, ys, ths], axis=1)


def _rotate_drive_rotate(a, b, sample):
    """Poses from ``a`` to ``b``: turn to face b, drive straight, turn to b's heading."""
    d = b[:2] - a[:2]
    dist = float(np.hypot(*d))
    out = []
    th = a[2]
    if dist > 1e-6:
        head = np.arctan2(d[1], d[0])
        dth = np.angle(np.exp(1j * (head - th)))
        # drive backwards when that needs less turning
        if abs(dth) > np.pi / 2:
            dth = np.angle(np.exp(1j * (head + np.pi - th)))
            dist = -dist
        n = max(1, int(np.ceil(abs(dth) * 0.3 / sample)))
        out.append(_arc(a, 0.0, dth, n))
        th = th + dth
        n = max(1, int(np.ceil(abs(dist) / sample)))
        out.append(_arc(np.r_[a[:2], th], dist, 0.0, n))
    last = np.r_[b[:2], th]
    dth = np.angle(np.exp(1j * (b[2] - th)))
    n = max(1, int(np.ceil(abs(dth) * 0.3 / sample)))
    out.append(_arc(last, 0.0, dth, n))
    return np.concatenate(out)


class LatticeSearch:
    """Hybrid-A* search for one (start, goal) pair on a planning context."""

    def __init__(self, ctx: PlanningContext, opts: SeedOptions, clearance: float):
        self.ctx, self.opts, self.clearance = ctx, opts, clearance
        self.circles = ctx.robot.footprint_circles
        dth = 2 * np.pi / opts.n_headings
        s, n = opts.step, max(2, int(np.ceil(opts.step / opts.sample)))
        nt = max(2, int(np.ceil(dth * 0.3 / opts.sample)))
        #: (length, dtheta, samples, cost)
        prims = [
            (s, 0.0, n, s),
            (s, dth, n, s * 1.05),
            (s, -dth, n, s * 1.05),
            (-s, 0.0, n, s * opts.reverse_cost),
            (-s, dth, n, s * opts.reverse_cost * 1.05),
            (-s, -dth, n, s * opts.reverse_cost * 1.05),
            (0.0, dth, nt, dth * opts.turn_cost),
            (0.0, -dth, nt, dth * opts.turn_cost),
        ]
        m = max(p[2] for p in prims)
        # every primitive as m poses relative to its start pose (padded by repeating the end)
        local = []
        for length, d, k, _ in prims:
            seg = _arc(np.zeros(3), length, d, k)
            local.append(np.vstack([seg, np.repeat(seg[-1:], m - k, axis=0)]))
        self.local = np.stack(local)  # (n_prims, m, 3)
        self.costs = np.array([p[3] for p in prims])
        #: the primitives' poses without the padding, one after another (sum k, 3)
        self.counts = np.array([p[2] for p in prims])
        self.flat = np.concatenate([seg[:k] for seg, k in zip(local, self.counts, strict=True)])
        self.first = np.r_[0, np.cumsum(self.counts)[:-1]]
        self._heading_field = None
        #: heap pops of the last search (its last A* run), for diagnostics
        self.pops = 0

    def expand(self, pose, keep=None):
        """World poses (K, m, 3) of the primitives from ``pose`` and their clearance (K,), m.

        ``keep`` (n_prims,) of bool selects the primitives (default: all).
        """
        local = self.local if keep is None else self.local[keep]
        c, s = np.cos(pose[2]), np.sin(pose[2])
        lx, ly = local[..., 0], local[..., 1]
        segs = np.stack(
            [pose[0] + c * lx - s * ly, pose[1] + s * lx + c * ly, pose[2] + local[..., 2]],
            axis=-1,
        )
        clr = footprint_clearance(self.ctx.costmap, self.circles, segs.reshape(-1, 3))
        return segs, clr.reshape(segs.shape[:2]).min(axis=1)

    def free(self, poses) -> bool:
        """True when every pose (P, 3) keeps the footprint ``clearance`` from the map."""
        return bool(
            footprint_clearance(self.ctx.costmap, self.circles, poses).min() >= self.clearance
        )

    def _keys(self, poses, fam: int = 0) -> list:
        """Closed-set keys (cell x, cell y, heading bin, ``fam``) of poses (K, 3)."""
        o = self.opts
        ij = np.floor(poses[:, :2] / o.xy_resolution).astype(int)
        k = np.round(poses[:, 2] / (2 * np.pi / o.n_headings)).astype(int) % o.n_headings
        f = [fam] * len(poses)
        return list(zip(ij[:, 0].tolist(), ij[:, 1].tolist(), k.tolist(), f, strict=True))

    def _heuristic(self, goal, geo, headings: bool = True):
        """h(poses (K, 3)) -> (K,): estimated cost from the poses to ``goal``, m.

        ``geo`` (nx, ny): the context's geodesic from the goal's footprint centre, m.

        The 2-D geodesic from the footprint centre to the goal's, raised to the
        heading-aware cost-to-go (:class:`HeadingField`) where that is finite;
        where the coarse field finds no way, the geodesic plus
        :data:`NO_WAY_PENALTY` (such states come last, but are still searched).
        ``headings`` False, or a map too large for the field: the geodesic alone.
        """
        cm = self.ctx.costmap
        hi = np.array(cm.shape) - 1
        field = self._field() if headings else None
        h3 = None if field is None else field.to_goal(goal)

        def h(poses):
            cx = poses[:, 0] + FOOTPRINT_CENTRE_X * np.cos(poses[:, 2])
            cy = poses[:, 1] + FOOTPRINT_CENTRE_X * np.sin(poses[:, 2])
            ij = np.floor((np.stack([cx, cy], axis=1) - cm.origin) / cm.resolution).astype(int)
            ij = np.clip(ij, 0, hi)
            g2 = geo[ij[:, 0], ij[:, 1]]
            if h3 is None:
                return g2
            v = h3[field.state(poses)]
            return np.where(np.isfinite(v), np.maximum(v, g2), g2 + NO_WAY_PENALTY)

        return h

    def _field(self):
        """The :class:`HeadingField` of this context (built once), or None on a large map."""
        if self._heading_field is None:
            nx, ny = self.ctx.costmap.shape
            n = -(-nx // COARSEN) * -(-ny // COARSEN) * self.opts.n_headings
            if n > MAX_STATES:
                self._heading_field = False
            else:
                o = self.opts
                self._heading_field = HeadingField(
                    self.ctx.costmap,
                    self.circles,
                    o.n_headings,
                    self.clearance,
                    o.reverse_cost,
                    o.turn_cost,
                )
        return self._heading_field or None

    def search(self, start, goal, max_expansions=None, deadline=None):
        """Dense base poses (M, 3) from ``start`` to ``goal`` (θ continuous), or None.

        Stops after ``max_expansions`` (default ``opts.max_expansions``) or at
        ``deadline`` (a ``time.perf_counter()`` value), whichever comes first.
        None at once when the footprint does not fit at ``goal``.
        """
        start, goal = np.asarray(start, float), np.asarray(goal, float)
        budget = self.opts.max_expansions if max_expansions is None else int(max_expansions)
        if not self.free(goal[None]):
            return None
        geo = self.ctx.geodesic_from(self.ctx.footprint_centre(goal))
        if not np.isfinite(self._heuristic(goal, geo, headings=False)(start[None])[0]):
            return None
        direct = _rotate_drive_rotate(start, goal, self.opts.sample)
        if np.hypot(*(goal[:2] - start[:2])) < 1.5 and self.free(direct):
            return np.vstack([start, direct])
        if self.opts.heading_heuristic and self._heading_field is None:
            # the heading-aware field costs a few tens of ms: first try without it
            h2 = self._heuristic(goal, geo, False)
            route = self._astar(start, goal, h2, min(budget, LAZY_FIELD), deadline, quiet=True)
            if route is not None or budget <= LAZY_FIELD:
                return route
        h = self._heuristic(goal, geo, headings=self.opts.heading_heuristic)
        return self._astar(start, goal, h, budget, deadline)

    def _astar(self, start, goal, h, budget, deadline, quiet=False):
        """The search proper: route (M, 3) or None after ``budget`` heap pops or at ``deadline``."""
        # pose, parent index, segment poses (a root's: from the start), family (see _roots)
        nodes, heap = [], []
        for fam, (seg, g0) in enumerate(self._roots(start, goal)):
            nodes.append((seg[-1], -1, seg, fam))
            heap.append((g0 + float(h(seg[-1:])[0]), g0, fam))
        heapq.heapify(heap)
        closed = set()
        it = 0
        while it < budget:
            if not heap or (deadline is not None and time.perf_counter() > deadline):
                self.pops = it
                return None
            batch = []
            while heap and len(batch) < BATCH and it < budget:
                _, g, k = heapq.heappop(heap)
                it += 1
                pose, fam = nodes[k][0], nodes[k][3]
                key = self._keys(pose[None], fam)[0]
                if key in closed:
                    continue
                closed.add(key)
                if self._near_goal(pose, goal) or (not batch and self._in_shot(pose, goal)):
                    tail = _rotate_drive_rotate(pose, goal, self.opts.sample)
                    if self.free(tail):
                        self.pops = it
                        return self._path(nodes, k, tail)
                batch.append((k, g))
            if batch:
                self._push_children(batch, closed, nodes, heap, h)
        self.pops = it
        if not quiet:
            log.debug("lattice search: expansion budget exhausted")
        return None

    def _push_children(self, batch, closed, nodes, heap, h):
        """Push the primitives from the nodes ``batch`` [(index, cost so far)] whose end is
        open and whose poses clear the map (checked all at once)."""
        ks = [k for k, _ in batch]
        poses = np.array([nodes[k][0] for k in ks])
        fams = [nodes[k][3] for k in ks]
        ends = self._ends(poses)  # (B, n_prims, 3)
        n_p = ends.shape[1]
        keys = self._keys(ends.reshape(-1, 3))
        keep = np.array([key[:3] + (fams[i // n_p],) not in closed for i, key in enumerate(keys)])
        b, p = np.divmod(np.flatnonzero(keep), n_p)
        if b.size == 0:
            return
        segs, clr = self._segments(poses, b, p)
        ok = np.flatnonzero(clr >= self.clearance)
        if ok.size == 0:
            return
        hs = h(np.array([segs[i][-1] for i in ok])).tolist()
        for i, hv in zip(ok.tolist(), hs, strict=True):
            bi, seg = int(b[i]), segs[i]
            g2 = batch[bi][1] + float(self.costs[p[i]])
            nodes.append((seg[-1], ks[bi], seg, fams[bi]))
            heapq.heappush(heap, (g2 + hv, g2, len(nodes) - 1))

    def _segments(self, poses, b, p):
        """Poses of primitive ``p[i]`` from ``poses[b[i]]`` (list of (k, 3)) and the smallest
        footprint clearance along each (K,), m."""
        counts = self.counts[p]
        offsets = np.r_[0, np.cumsum(counts)[:-1]]
        idx = np.repeat(self.first[p] - offsets, counts) + np.arange(counts.sum())
        loc = self.flat[idx]
        base = poses[np.repeat(b, counts)]
        c, s = np.cos(base[:, 2]), np.sin(base[:, 2])
        world = np.stack(
            [
                base[:, 0] + c * loc[:, 0] - s * loc[:, 1],
                base[:, 1] + s * loc[:, 0] + c * loc[:, 1],
                base[:, 2] + loc[:, 2],
            ],
            axis=1,
        )
        clr = footprint_clearance(self.ctx.costmap, self.circles, world)
        return np.split(world, offsets[1:]), np.minimum.reduceat(clr, offsets)

    def _ends(self, poses):
        """End poses (B, n_prims, 3) of the primitives from ``poses`` (B, 3)."""
        end = self.local[:, -1]
        c, s = np.cos(poses[:, 2, None]), np.sin(poses[:, 2, None])
        return np.stack(
            [
                poses[:, 0, None] + c * end[:, 0] - s * end[:, 1],
                poses[:, 1, None] + s * end[:, 0] + c * end[:, 1],
                poses[:, 2, None] + end[:, 2],
            ],
            axis=2,
        )

    def _in_shot(self, pose, goal) -> bool:
        """True within :data:`SHOT_RADIUS` of the goal, facing it or away from it within one
        heading bin (the best node of each batch then tries the rotate–drive–rotate
        connection: a passage entered at one heading only, the goal down a corridor)."""
        d = goal[:2] - pose[:2]
        if float(np.hypot(*d)) >= SHOT_RADIUS:
            return False
        off = np.angle(np.exp(1j * (np.arctan2(d[1], d[0]) - pose[2])))
        return min(abs(off), np.pi - abs(off)) < 2 * np.pi / self.opts.n_headings

    def _near_goal(self, pose, goal) -> bool:
        d = np.hypot(*(goal[:2] - pose[:2]))
        return d < self.opts.goal_radius and abs(np.angle(np.exp(1j * (goal[2] - pose[2])))) < (
            self.opts.goal_heading + 2.0 * d
        )

    def _roots(self, start, goal) -> list:
        """``[(poses (P, 3) from the start, cost)]`` of the search's roots, one per family.

        Every primitive changes the heading by whole bins, so the headings a search
        visits are the start's plus multiples of 2π/n_headings. Family 0 is rooted
        at the start; family 1 (when the turn clears the map) after turning in place
        to the nearest heading k·2π/n_headings, so that axis-aligned passages are
        open to it. The families do not share closed cells; family 0 starts
        :data:`UNSNAPPED_COST` behind unless the goal is within :data:`SHORT_SEARCH`.
        """
        o = self.opts
        dth = 2 * np.pi / o.n_headings
        turn = np.round(start[2] / dth) * dth - start[2]
        roots = [(start[None], 0.0)]
        if abs(turn) > 1e-3:
            n = max(1, int(np.ceil(abs(turn) * 0.3 / o.sample)))
            lead = np.vstack([start[None], _arc(start, 0.0, turn, n)])
            if self.free(lead[1:]):
                near = np.hypot(*(goal[:2] - start[:2])) < SHORT_SEARCH
                roots = [(start[None], 0.0 if near else UNSNAPPED_COST)]
                roots.append((lead, abs(turn) * o.turn_cost))
        return roots

    @staticmethod
    def _path(nodes, k, tail):
        segs = [tail]
        while k >= 0:
            segs.append(nodes[k][2])
            k = nodes[k][1]
        return np.vstack(list(reversed(segs)))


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


#: the last base route computed (key: context, start, goal, clearance)
_ROUTES: dict = {}

#: whole-body window at the end of a long drive (m of route, turns weighted), and the route
#: length from which a drive is split into a base-only part and that window
WINDOW = 5.0
LONG_ROUTE = 8.0
#: knot spacing of the base-only part of a long drive, m
PREFIX_SPACING = 0.5


def plan_seed(
    ctx: PlanningContext,
    q_start,
    q_goal,
    n_knots: int | None,
    opts: SeedOptions | None = None,
    deadline=None,
):
    """Seed path (N, 9) from ``q_start`` to ``q_goal``, or None when no route exists.

    ``n_knots`` None: N from the route length and the arm travel
    (:func:`wbmp.planning.seed.knots.knots_for`). ``deadline``: a
    ``time.perf_counter()`` value at which the searches give up.
    """
    _, seed = plan_seed_split(ctx, q_start, q_goal, n_knots, opts, deadline, split=False)
    return seed


def plan_seed_split(
    ctx: PlanningContext,
    q_start,
    q_goal,
    n_knots: int | None,
    opts: SeedOptions | None = None,
    deadline=None,
    split: bool = True,
):
    """``(prefix, seed)``: a long drive split into a base-only part and a whole-body window.

    When ``split`` and the route is longer than :data:`LONG_ROUTE` (and ``n_knots`` is
    None), ``prefix`` (P, 9) holds the route's first part as knots (one at every turn
    and leg end, legs cut every :data:`PREFIX_SPACING` m; the arm in its start
    posture) — exact differential-drive motion, already clear of the map for the
    base footprint — and ``seed`` is the optimiser's seed over the last
    :data:`WINDOW` m, starting where ``prefix`` ends. Otherwise ``prefix`` is None
    and ``seed`` covers the whole route. ``(None, None)`` when no route exists.
    """
    opts = opts or SeedOptions()
    goal_base = q_goal[:3].copy()
    goal_base[2] = q_start[2] + np.angle(np.exp(1j * (goal_base[2] - q_start[2])))
    key = (id(ctx), q_start[:3].tobytes(), goal_base.tobytes(), ctx.clearance)
    hit = _ROUTES.get(key)
    if hit is None or hit[0] is not ctx:  # the same drive, seeded again for another unfolding
        _ROUTES.clear()
        _ROUTES[key] = (ctx, base_route(ctx, q_start[:3], goal_base, opts, deadline=deadline))
    route = _ROUTES[key][1]
    if route is None:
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
    """Knots (P, 9) of a base-only route with the arm held in its start posture."""
    from wbmp.planning.seed.knots import _pieces

    n = max(len(_pieces(route)) + 1, int(np.ceil(route_length(route) / PREFIX_SPACING)) + 1)
    base = piecewise_knots(route, n)
    if base is None:
        base, _ = resample_route(route, n)
    base[0] = q_start[:3]
    return np.hstack([base, np.repeat(np.asarray(q_start, float)[None, 3:], len(base), axis=0)])
