"""Heading-aware cost-to-go of the lattice search: Dijkstra over (cell, heading bin).

The 2-D geodesic of the planning context ignores the footprint's heading: in
front of a gap the base can enter only after a turn it has no room for, a
search guided by it floods every heading of every cell before the gap. This
field is the cost to the goal of a coarse differential drive — drive forwards
or backwards along the heading to a neighbouring cell, turn in place by one
heading bin — over the (cell, heading) states where the footprint fits, so it
accounts for where the base can turn and which way it can face.

The footprint test per state is approximate (circle centres rounded to the
costmap's cells, a cell is free when the footprint fits at any of its four fine
cells), so the field only guides the search: every pose the search returns is
still checked exactly.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from wbmp.planning.core.context import FOOTPRINT_CENTRE_X

#: the field's cells are this many costmap cells wide
COARSEN = 2
#: states (coarse cells x headings) above which the field is not built
MAX_STATES = 400_000


def heading_free(costmap, circles, n_headings: int, clearance: float) -> np.ndarray:
    """Bool (n_headings, nx, ny): the footprint, centred on the cell, fits at that heading.

    Each circle centre is rounded to the nearest costmap cell (an error of at
    most half a cell diagonal, granted as slack), cells outside the map are blocked.
    """
    d = costmap.dist
    nx, ny = d.shape
    res = costmap.resolution
    slack = 0.5 * np.sqrt(2.0) * res
    rel = np.asarray(circles, float)
    rel = np.c_[rel[:, 0] - FOOTPRINT_CENTRE_X, rel[:, 1], rel[:, 2]]
    pad = int(np.ceil(np.hypot(rel[:, 0], rel[:, 1]).max() / res)) + 1
    big = np.pad(d, pad, constant_values=-1.0)
    out = np.empty((n_headings, nx, ny), bool)
    for k in range(n_headings):
        th = 2 * np.pi * k / n_headings
        c, s = np.cos(th), np.sin(th)
        di = np.round((c * rel[:, 0] - s * rel[:, 1]) / res).astype(int)
        dj = np.round((s * rel[:, 0] + c * rel[:, 1]) / res).astype(int)
        m = np.full((nx, ny), np.inf)
        for a, b, r in zip(di, dj, rel[:, 2], strict=True):
            np.minimum(m, big[pad + a : pad + a + nx, pad + b : pad + b + ny] - r, out=m)
        out[k] = m + slack >= clearance
    return out


class HeadingField:
    """Cost-to-go over (coarse cell, heading bin) states of one costmap and footprint.

    Parameters
    ----------
    costmap : BaseCostmap
    circles : ndarray (C, 3)
        Footprint circles (x, y, r) in base_link, m.
    n_headings : int
    clearance : float
        Footprint clearance, m.
    reverse_cost, turn_cost : float
        Cost factor of driving backwards; cost per rad of turning in place.
    """

    def __init__(self, costmap, circles, n_headings, clearance, reverse_cost, turn_cost):
        self.costmap, self.n = costmap, int(n_headings)
        fine = heading_free(costmap, circles, self.n, clearance)
        nh, nx, ny = fine.shape
        cx, cy = -(-nx // COARSEN), -(-ny // COARSEN)
        pad = np.zeros((nh, cx * COARSEN, cy * COARSEN), bool)
        pad[:, :nx, :ny] = fine
        self.free = pad.reshape(nh, cx, COARSEN, cy, COARSEN).any(axis=(2, 4))
        self.res = costmap.resolution * COARSEN
        self.graph = self._graph(reverse_cost, turn_cost)

    def _graph(self, reverse_cost, turn_cost) -> csr_matrix:
        """Reversed edges (to the state a move starts from) of drives and turns, costs in m."""
        nh, cx, cy = self.free.shape
        ids = np.arange(nh * cx * cy).reshape(nh, cx, cy)
        rows, cols, vals = [], [], []
        for k in range(nh):
            th = 2 * np.pi * k / nh
            a, b = int(np.round(2 * np.cos(th))), int(np.round(2 * np.sin(th)))
            length = np.hypot(a, b) * self.res
            for sgn, cost in ((1, length), (-1, length * reverse_cost)):
                src, dst = self._shift_pairs(k, sgn * a, sgn * b)
                ok = self.free[k][src] & self.free[k][dst]
                if max(abs(a), abs(b)) == 2:
                    ok &= self._mid_free(k, src, sgn * a, sgn * b)
                rows.append(ids[k][dst][ok])  # reversed: dst -> src
                cols.append(ids[k][src][ok])
                vals.append(np.full(int(ok.sum()), cost))
            k2 = (k + 1) % nh
            ok = self.free[k] & self.free[k2]
            dth = 2 * np.pi / nh * turn_cost
            rows += [ids[k][ok], ids[k2][ok]]
            cols += [ids[k2][ok], ids[k][ok]]
            vals += [np.full(int(ok.sum()), dth)] * 2
        n = nh * cx * cy
        rc = (np.concatenate(rows), np.concatenate(cols))
        return csr_matrix((np.concatenate(vals), rc), (n, n))

    def _shift_pairs(self, k, a, b):
        """Index tuples (src, dst) of the cells (i, j) and (i + a, j + b) both in the grid."""
        _, cx, cy = self.free.shape
        si = slice(max(0, -a), cx - max(0, a))
        sj = slice(max(0, -b), cy - max(0, b))
        di = slice(max(0, a), cx - max(0, -a))
        dj = slice(max(0, b), cy - max(0, -b))
        return (si, sj), (di, dj)

    def _mid_free(self, k, src, a, b):
        """The cell halfway along a two-cell drive (rounded towards the start) is free."""
        _, cx, cy = self.free.shape
        ma, mb = int(np.fix(a / 2)), int(np.fix(b / 2))
        i = np.arange(cx)[src[0]] + ma
        j = np.arange(cy)[src[1]] + mb
        return self.free[k][np.ix_(i, j)]

    def to_goal(self, goal) -> np.ndarray:
        """Cost-to-go (n_headings, cx, cy), m, to the state of base pose ``goal`` (3,)."""
        k, i, j = self.state(np.asarray(goal, float)[None])
        src = np.ravel_multi_index((k[0], i[0], j[0]), self.free.shape)
        return dijkstra(self.graph, indices=int(src)).reshape(self.free.shape)

    def state(self, poses):
        """(heading bin, cell i, cell j) index arrays (K,) of base poses (K, 3)."""
        th = poses[:, 2]
        cx = poses[:, 0] + FOOTPRINT_CENTRE_X * np.cos(th)
        cy = poses[:, 1] + FOOTPRINT_CENTRE_X * np.sin(th)
        return self.state_of(cx, cy, th)

    def state_of(self, cx, cy, th):
        """:meth:`state` of the poses whose footprint centres are (``cx``, ``cy``) (K,), m,
        at headings ``th`` (K,), rad."""
        ox, oy = self.costmap.origin
        _, nx, ny = self.free.shape
        i = np.minimum(np.maximum(np.floor((cx - ox) / self.res).astype(np.intp), 0), nx - 1)
        j = np.minimum(np.maximum(np.floor((cy - oy) / self.res).astype(np.intp), 0), ny - 1)
        k = np.round(th / (2 * np.pi / self.n)).astype(np.intp) % self.n
        return k, i, j
