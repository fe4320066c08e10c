"""8-connected graphs over the free cells of a 2-D grid, and shortest cell routes on them.

Used by the route guide and the geodesic distances of the planning context, by the
narrow-passage diagnosis of the seed and by the sequential baseline's navfn-like
planner: one graph construction, one predecessor walk.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

#: the four neighbour offsets whose edges (both directions) make the 8-connected graph
_OFFSETS = ((1, 0), (0, 1), (1, 1), (1, -1))


def free_cell_graph(free, res: float, penalty=None) -> tuple[np.ndarray, csr_matrix]:
    """8-connected graph over ``free`` cells.

    Parameters
    ----------
    free : ndarray (nx, ny) of bool
        Cells that are nodes.
    res : float
        Cell size, m.
    penalty : ndarray (nx, ny), optional
        Per-cell length factor (≥ 1); an edge's length is its geometric length
        times the mean of its two cells' factors.

    Returns
    -------
    idx : ndarray (nx, ny) of int
        Node index of each cell, −1 where not free (nodes in row-major cell order).
    graph : scipy.sparse.csr_matrix (n, n)
        Symmetric edge lengths, m.
    """
    nx, ny = free.shape
    idx = -np.ones((nx, ny), int)
    idx[free] = np.arange(free.sum())
    rows, cols, w = [], [], []
    for di, dj in _OFFSETS:
        sa = (slice(max(0, -di), nx - max(0, di)), slice(max(0, -dj), ny - max(0, dj)))
        sb = (
            slice(max(0, di), nx - max(0, -di) or None),
            slice(max(0, dj), ny - max(0, -dj) or None),
        )
        ok = free[sa] & free[sb]
        ia, ib = idx[sa][ok], idx[sb][ok]
        length = np.full(ia.size, res * np.hypot(di, dj))
        if penalty is not None:
            length = length * 0.5 * (penalty[sa][ok] + penalty[sb][ok])
        rows += [ia, ib]
        cols += [ib, ia]
        w += [length, length]
    n = int(free.sum())
    g = csr_matrix((np.concatenate(w), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
    return idx, g


def route_cells(idx, graph, a, b) -> np.ndarray | None:
    """Cells (K, 2) of the shortest route from cell ``a`` to cell ``b``, or None.

    Parameters
    ----------
    idx, graph : the output of :func:`free_cell_graph`.
    a, b : tuple (i, j)
        Start and goal cells; None is returned when either is not a node or ``b``
        cannot be reached from ``a``.
    """
    na, nb = idx[tuple(a)], idx[tuple(b)]
    if na < 0 or nb < 0:
        return None
    _, pred = dijkstra(graph, indices=nb, return_predecessors=True)
    node, path = na, []
    while node >= 0:
        path.append(node)
        node = pred[node]
    if path[-1] != nb:
        return None
    return np.argwhere(idx >= 0)[np.array(path)]
