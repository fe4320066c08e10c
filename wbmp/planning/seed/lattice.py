"""The base's lattice search: a hybrid-A* on the base costmap.

:func:`wbmp.planning.seed.base_route.base_route` follows the obstacle-aware 2-D
route and repairs the places where the footprint does not fit with this search
(:class:`LatticeSearch`). The search is a hybrid-A*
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
:func:`~wbmp.perception.costmap.footprint_clearance`.
"""

from __future__ import annotations

import heapq
import logging
import math
from dataclasses import dataclass

import numpy as np

from wbmp.perception.costmap import footprint_clearance
from wbmp.planning.core.budget import CountBudget
from wbmp.planning.core.context import FOOTPRINT_CENTRE_X, PlanningContext
from wbmp.planning.seed.heading_field import COARSEN, MAX_STATES, HeadingField
from wbmp.planning.seed.primitives import arc_poses, plainly_farther, rotate_drive_rotate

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
#: closed-set keys pack the lattice cell (x, y) with this offset and bit width (cells of
#: ``xy_resolution`` within ±2^19 of the origin: ±52 km at 0.1 m)
KEY_OFFSET, KEY_BITS = 1 << 19, 21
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
        :data:`REPAIR_EXPANSIONS`): a count, never a time, so that the same search
        gives the same route on any machine. At 0.2-0.3 ms of CPU a pop on the
        project's 2-core machine the search gives up within about 0.5-0.75 s; the routes
        found in the dynamic benchmark's replans took at most about 1000.
    goal_radius, goal_heading : float
        Distance (m) and heading difference (rad) from which the analytic
        connection to the goal is tried.
    unfold_fraction : float
        Fraction of the knots over which the arm unfolds at the end.
    heading_heuristic : bool
        Guide the search with the heading-aware cost-to-go
        (:class:`wbmp.planning.seed.heading_field.HeadingField`) as well as the
        2-D geodesic.
    request_expansions : int or None
        Heap pops of all the lattice searches of one planning request together
        (:class:`wbmp.planning.core.budget.CountBudget`); None: the pipeline's
        default (``PLAN_EXPANSIONS``, a replan's ``REPLAN_EXPANSIONS``), and only each
        search's own bound when a route is searched outside a planning request.
    tight_fraction : float
        The search keeps the footprint at least ``tight_fraction × clearance`` from the
        map; between that and the full clearance (the *tight band*) a primitive is
        allowed at a higher cost, see ``tight_cost``. A seed is a guess that the
        optimiser pushes out to the full sphere clearance, and a fused map's surfaces
        lie up to a voxel proud of the true ones, so demanding the full footprint
        clearance of the seed closes doors the optimiser passes (1: the full clearance,
        no band).
    tight_cost : float
        Cost multiplier added per unit of the band entered: a primitive whose footprint
        keeps clearance ``c`` costs ``1 + tight_cost × (clearance − c) / clearance``
        times its length (the inflation cost of a ROS costmap, where cost grows as
        the footprint nears obstacles [1]), so the band is used only where the room
        leaves no wider way.

    References
    ----------
    [1] D. V. Lu, D. Hershberger, W. D. Smart, "Layered costmaps for context-sensitive
        navigation", IROS 2014.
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
    request_expansions: int | None = None
    #: tuned on problems/bench_dynamic and the dev-seed (seed 1) box_past_door rooms of
    #: ``wbmp bench --fresh --dynamic``: a 1.02 m door with a box 1.19 m past it is passed
    #: at 2-3 cm of footprint clearance in the fused map (0.05 m asked)
    tight_fraction: float = 0.4
    tight_cost: float = 1.0

    def __post_init__(self):
        if self.step <= 0 or self.n_headings < 4 or self.xy_resolution <= 0:
            raise ValueError("SeedOptions: step, n_headings, xy_resolution must be positive")
        if self.max_expansions < 1:
            raise ValueError(f"SeedOptions.max_expansions must be >= 1, got {self.max_expansions}")
        if self.request_expansions is not None and self.request_expansions < 1:
            r = self.request_expansions
            raise ValueError(f"SeedOptions.request_expansions must be >= 1 or None, got {r}")
        if not 0.0 <= self.tight_fraction <= 1.0 or self.tight_cost < 0.0:
            raise ValueError(
                "SeedOptions: tight_fraction must lie in [0, 1] and tight_cost be >= 0, got "
                f"{self.tight_fraction}, {self.tight_cost}"
            )


class LatticeSearch:
    """Hybrid-A* search for one (start, goal) pair on a planning context."""

    def __init__(self, ctx: PlanningContext, opts: SeedOptions, clearance: float):
        self.ctx, self.opts, self.clearance = ctx, opts, float(clearance)
        #: the footprint clearance every pose keeps, m (the tight band's floor)
        self.hard = self.clearance * opts.tight_fraction
        self.circles = ctx.robot.footprint_circles
        dth = 2 * np.pi / opts.n_headings
        #: the heading bin, rad
        self.dth = dth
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
            seg = arc_poses(np.zeros(3), length, d, k)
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

    def free(self, poses, tight: bool = False) -> bool:
        """True when every pose (P, 3) keeps the footprint's clearance from the map (``tight``:
        only the tight band's floor). The analytic connections carry no cost, so only
        the goal and the short connection to it from within ``goal_radius`` may use the
        band; the primitives pay for it (:meth:`tight_factor`)."""
        floor = self.hard if tight else self.clearance
        return bool(footprint_clearance(self.ctx.costmap, self.circles, poses).min() >= floor)

    def tight_factor(self, clr) -> np.ndarray:
        """Cost multipliers (K,) of primitives whose footprint keeps clearances ``clr`` (K,), m."""
        if self.clearance <= 0.0:
            return np.ones_like(clr)
        depth = np.clip((self.clearance - clr) / self.clearance, 0.0, 1.0)
        return 1.0 + self.opts.tight_cost * depth

    def _keys(self, poses, fams) -> list:
        """Closed-set keys (ints) of poses (K, 3) in families ``fams`` (K,) of int: the
        lattice cell x, cell y, heading bin and family packed into one integer."""
        o = self.opts
        ij = np.floor(poses[:, :2] / o.xy_resolution).astype(np.int64) + KEY_OFFSET
        k = np.round(poses[:, 2] / self.dth).astype(np.int64) % o.n_headings
        code = ((ij[:, 0] << KEY_BITS) + ij[:, 1]) * o.n_headings + k
        return (code * 2 + fams).tolist()

    def _key(self, pose, fam: int) -> int:
        """The key of :meth:`_keys` for one pose (3,), in plain Python (the same integers)."""
        o = self.opts
        i = math.floor(pose[0] / o.xy_resolution) + KEY_OFFSET
        j = math.floor(pose[1] / o.xy_resolution) + KEY_OFFSET
        k = round(float(pose[2] / self.dth)) % o.n_headings
        return (((i << KEY_BITS) + j) * o.n_headings + k) * 2 + fam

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
        field = self._field() if headings else None
        h3 = None if field is None else field.to_goal(goal)
        ox, oy = cm.origin
        hx, hy = cm.shape[0] - 1, cm.shape[1] - 1

        def h(poses):
            th = poses[:, 2]
            cx = poses[:, 0] + FOOTPRINT_CENTRE_X * np.cos(th)
            cy = poses[:, 1] + FOOTPRINT_CENTRE_X * np.sin(th)
            i = np.minimum(np.maximum(np.floor((cx - ox) / cm.resolution).astype(np.intp), 0), hx)
            j = np.minimum(np.maximum(np.floor((cy - oy) / cm.resolution).astype(np.intp), 0), hy)
            g2 = geo[i, j]
            if h3 is None:
                return g2
            v = h3[field.state_of(cx, cy, th)]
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
                    self.hard,
                    o.reverse_cost,
                    o.turn_cost,
                )
        return self._heading_field or None

    def search(self, start, goal, max_expansions=None, budget: CountBudget | None = None):
        """Dense base poses (M, 3) from ``start`` to ``goal`` (θ continuous), or None.

        Stops after ``max_expansions`` heap pops (default ``opts.max_expansions``; a
        count, no clock), or fewer when the request's ``budget`` has fewer left (its
        pops are booked there). None at once when the footprint does not fit at
        ``goal`` or the budget is spent.
        """
        start, goal = np.asarray(start, float), np.asarray(goal, float)
        want = self.opts.max_expansions if max_expansions is None else int(max_expansions)
        budget = budget if budget is not None else CountBudget()
        self.pops = 0
        if not self.free(goal[None], tight=True):
            return None
        if budget.grant(want) <= 0:
            log.debug("lattice search: the request's expansion budget is spent")
            return None
        geo = self.ctx.geodesic_from(self.ctx.footprint_centre(goal))
        if not np.isfinite(self._heuristic(goal, geo, headings=False)(start[None])[0]):
            return None
        direct = rotate_drive_rotate(start, goal, self.opts.sample)
        if np.hypot(*(goal[:2] - start[:2])) < 1.5 and self.free(direct):
            return np.vstack([start, direct])
        lazy = 0
        if self.opts.heading_heuristic and self._heading_field is None:
            # the heading-aware field costs a few tens of ms: first try without it
            h2 = self._heuristic(goal, geo, False)
            n = budget.grant(min(want, LAZY_FIELD))
            route = self._astar(start, goal, h2, n, quiet=True)
            budget.spend(self.pops)
            lazy = self.pops
            if route is not None or want <= LAZY_FIELD or budget.exhausted:
                return route
        h = self._heuristic(goal, geo, headings=self.opts.heading_heuristic)
        route = self._astar(start, goal, h, budget.grant(want))
        budget.spend(self.pops)
        self.pops += lazy
        return route

    def _astar(self, start, goal, h, budget, quiet=False):
        """The search proper: route (M, 3) or None after ``budget`` heap pops."""
        # pose, parent index, segment poses (a root's: from the start), family (see _roots)
        nodes, heap = [], []
        for fam, (seg, g0) in enumerate(self._roots(start, goal)):
            nodes.append((seg[-1], -1, seg, fam))
            heap.append((g0 + float(h(seg[-1:])[0]), g0, fam))
        heapq.heapify(heap)
        closed = set()
        it = 0
        while it < budget:
            if not heap:
                self.pops = it
                return None
            batch = []
            while heap and len(batch) < BATCH and it < budget:
                _, g, k = heapq.heappop(heap)
                it += 1
                pose, fam = nodes[k][0], nodes[k][3]
                key = self._key(pose, fam)
                if key in closed:
                    continue
                closed.add(key)
                near = self._near_goal(pose, goal)
                if near or (not batch and self._in_shot(pose, goal)):
                    tail = rotate_drive_rotate(pose, goal, self.opts.sample)
                    if self.free(tail, tight=near):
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
        keys = self._keys(ends.reshape(-1, 3), np.repeat(fams, n_p))
        keep = [i for i, key in enumerate(keys) if key not in closed]
        b, p = np.divmod(np.array(keep, dtype=np.intp), n_p)
        if b.size == 0:
            return
        world, first, clr = self._segments(poses, b, p)
        ok = np.flatnonzero(clr >= self.hard)
        if ok.size == 0:
            return
        start, stop = first[ok].tolist(), first[ok + 1].tolist()
        hs = h(world[first[ok + 1] - 1]).tolist()
        cost = self.costs[p[ok]] * self.tight_factor(clr[ok])
        for i, a, z, hv, ci in zip(b[ok].tolist(), start, stop, hs, cost.tolist(), strict=True):
            seg = world[a:z]
            g2 = batch[i][1] + ci
            nodes.append((seg[-1], ks[i], seg, fams[i]))
            heapq.heappush(heap, (g2 + hv, g2, len(nodes) - 1))

    def _segments(self, poses, b, p):
        """The poses of primitive ``p[i]`` from ``poses[b[i]]``, one after another (M, 3),
        where each primitive's start (K + 1,: ``world[first[i]:first[i + 1]]``), and the
        smallest footprint clearance along each (K,), m."""
        counts = self.counts[p]
        first = np.zeros(len(p) + 1, dtype=np.intp)
        np.cumsum(counts, out=first[1:])
        idx = np.repeat(self.first[p] - first[:-1], counts) + np.arange(first[-1])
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
        return world, first, np.minimum.reduceat(clr, first[:-1])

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
        if plainly_farther(pose, goal, SHOT_RADIUS):
            return False
        d = goal[:2] - pose[:2]
        if float(np.hypot(*d)) >= SHOT_RADIUS:
            return False
        off = np.angle(np.exp(1j * (np.arctan2(d[1], d[0]) - pose[2])))
        return min(abs(off), np.pi - abs(off)) < 2 * np.pi / self.opts.n_headings

    def _near_goal(self, pose, goal) -> bool:
        if plainly_farther(pose, goal, self.opts.goal_radius):
            return False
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
            lead = np.vstack([start[None], arc_poses(start, 0.0, turn, n)])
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
