"""The shared 8-connected free-cell graph: lengths and routes against hand computations."""

import numpy as np
from scipy.sparse.csgraph import dijkstra

from wbmp.planning.core.grid_graph import free_cell_graph, route_cells


def test_open_grid_distance_is_octile():
    free = np.ones((12, 7), bool)
    idx, g = free_cell_graph(free, 0.05)
    d = dijkstra(g, indices=idx[0, 0])
    # octile distance to every cell: max(di, dj) - min(di, dj) straight + min diagonal steps
    i, j = np.nonzero(free)
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    expected = 0.05 * ((hi - lo) + np.sqrt(2) * lo)
    np.testing.assert_allclose(d[idx[i, j]], expected, atol=1e-12)


def test_route_goes_round_a_wall_and_penalty_scales_lengths():
    free = np.ones((9, 9), bool)
    free[4, :7] = False  # a wall with a gap at j = 7, 8
    idx, g = free_cell_graph(free, 1.0)
    cells = route_cells(idx, g, (0, 0), (8, 0))
    assert tuple(cells[0]) == (0, 0) and tuple(cells[-1]) == (8, 0)
    assert free[cells[:, 0], cells[:, 1]].all()
    steps = np.abs(np.diff(cells, axis=0))
    assert steps.max() == 1 and (steps.sum(axis=1) > 0).all()  # 8-connected moves only
    assert cells[:, 1].max() >= 7  # through the gap
    _, g2 = free_cell_graph(free, 1.0, penalty=np.full(free.shape, 3.0))
    np.testing.assert_allclose(g2.data, 3.0 * g.data)
    free[4, 7:] = False  # close the gap: no route
    idx, g = free_cell_graph(free, 1.0)
    assert route_cells(idx, g, (0, 0), (8, 0)) is None
