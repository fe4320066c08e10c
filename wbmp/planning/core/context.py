"""What every planning stage needs to know about one problem, bundled once."""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.sparse.csgraph import dijkstra

from wbmp.perception.costmap import BaseCostmap, free_components
from wbmp.planning.core.grid_graph import free_cell_graph, route_cells
from wbmp.planning.core.kin import PlannerKinematics
from wbmp.robot import Robot

#: radius of the largest circle inside the base footprint (half its width), m
INSCRIBED_RADIUS = 0.34
#: footprint centre in base_link (x), m
FOOTPRINT_CENTRE_X = 0.0725


@dataclass(frozen=True)
class PlanningContext:
    """Robot, fields and derived maps for one problem.

    Attributes
    ----------
    robot, kin : the robot and its planner kinematics.
    sdf : wbmp.perception.sdf.SignedDistanceField
        3-D signed distance of the map, m.
    costmap : BaseCostmap
        2-D distance field of the base's height band.
    labels : ndarray (nx, ny) of int
        Connected components of cells where the inscribed circle fits.
    clearance : float
        Distance to keep between robot geometry and the map, m.
    """

    robot: Robot
    kin: PlannerKinematics
    sdf: object
    costmap: BaseCostmap
    labels: np.ndarray
    clearance: float

    @classmethod
    def build(cls, robot, kin, sdf, mask3d, origin, resolution, clearance, costmap=None):
        """Context of a map; ``costmap`` (a prebuilt :class:`BaseCostmap`) skips its build."""
        cm = costmap if costmap is not None else BaseCostmap.from_mask3d(mask3d, origin, resolution)
        labels = free_components(cm, INSCRIBED_RADIUS + 0.5 * clearance)
        return cls(robot, kin, sdf, cm, labels, float(clearance))

    @property
    def sphere_clearance(self) -> float:
        """Clearance demanded of the spheres in the 3-D SDF, m.

        The SDF stores the distance to the nearest occupied voxel centre less half a
        voxel: exact facing a voxel's face, up to (√3 − 1)/2 of a voxel too large
        towards its corner. Adding that excess everywhere cost more goals than it
        saved (measured with ``wbmp bench``), so the requested clearance is used and
        the exact verification catches the rare corner contact; the planner then
        re-optimises with the clearance raised by the contact found.
        """
        return self.clearance

    @property
    def circle_clearance(self) -> float:
        """Clearance of the footprint circles in the 2-D field, m (see
        :attr:`sphere_clearance`)."""
        return self.clearance

    def footprint_centre(self, pose) -> np.ndarray:
        """World (x, y) (2,) of the footprint centre at base pose (3,)."""
        x, y, th = pose
        return np.array([x + FOOTPRINT_CENTRE_X * np.cos(th), y + FOOTPRINT_CENTRE_X * np.sin(th)])

    def component(self, pose) -> int:
        """Free-space component label of a base pose (0: not in free space)."""
        i, j = self.costmap.cell_of(self.footprint_centre(pose)[None])[0]
        return int(self.labels[i, j])

    @functools.cached_property
    def _graph(self):
        """(cell index map (nx, ny), csr graph of 8-connected free cells with lengths, m)."""
        return free_cell_graph(self.labels > 0, self.costmap.resolution)

    @functools.cached_property
    def _route_graph(self):
        """Like :attr:`_graph`, each edge's length raised near obstacles (a route guide)."""
        d0, k = ROUTE_COMFORT
        penalty = 1.0 + k * np.clip((d0 - self.costmap.dist) / d0, 0.0, 1.0)
        return free_cell_graph(self.labels > 0, self.costmap.resolution, penalty)

    def route_graphs(self) -> None:
        """Build the Dijkstra graphs of :meth:`geodesic_from` and :meth:`route` now."""
        self._graph, self._route_graph  # noqa: B018 (cached properties)

    def geodesic_from(self, xy) -> np.ndarray:
        """Obstacle-aware distance (nx, ny) in m from world point ``xy`` over free cells.

        8-connected Dijkstra over cells where the inscribed circle fits; np.inf
        where unreachable. The graph is built once per context.
        """
        idx, g = self._graph
        i, j = self.costmap.cell_of(np.asarray(xy, float)[None])[0]
        out = np.full(idx.shape, np.inf)
        if idx[i, j] < 0:
            return out
        out[idx >= 0] = dijkstra(g, indices=idx[i, j])
        return out

    def route(self, a, b):
        """Cell-centre polyline (K, 2), m, of the 2-D route from ``a`` to ``b`` (world xy), or None.

        Dijkstra over free cells (as :meth:`geodesic_from`) with edges near obstacles
        made longer (up to ``1 + ROUTE_COMFORT[1]`` times within ``ROUTE_COMFORT[0]`` m
        of the map), so the route keeps to the middle of passages. None when ``b``
        cannot be reached from ``a``.
        """
        idx, g = self._route_graph
        ia = tuple(self.costmap.cell_of(np.asarray(a, float)[None])[0])
        ib = tuple(self.costmap.cell_of(np.asarray(b, float)[None])[0])
        c = route_cells(idx, g, ia, ib)
        if c is None:
            return None
        xs, ys = self.costmap.cell_centres()
        return np.stack([xs[c[:, 0]], ys[c[:, 1]]], axis=1)


#: (distance m, extra length factor) of the route guide: edges within the distance of the
#: map are up to 1 + factor times longer, linearly
ROUTE_COMFORT = (0.6, 3.0)
