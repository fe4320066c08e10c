"""What every planning stage needs to know about one problem, bundled once."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from wbmp.planning.core.costmap import BaseCostmap, free_components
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

    def geodesic_from(self, xy) -> np.ndarray:
        """Obstacle-aware distance (nx, ny) in m from world point ``xy`` over free cells.

        8-connected Dijkstra over cells where the inscribed circle fits; np.inf
        where unreachable.
        """
        free = self.labels > 0
        nx, ny = free.shape
        idx = -np.ones((nx, ny), int)
        idx[free] = np.arange(free.sum())
        rows, cols, w = [], [], []
        res = self.costmap.resolution
        for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
            a = free[max(0, -di) : nx - max(0, di), max(0, -dj) : ny - max(0, dj)]
            b = free[max(0, di) : nx - max(0, -di) or None, max(0, dj) : ny - max(0, -dj) or None]
            ok = a & b
            ia = idx[max(0, -di) : nx - max(0, di), max(0, -dj) : ny - max(0, dj)][ok]
            ib = idx[max(0, di) : nx - max(0, -di) or None, max(0, dj) : ny - max(0, -dj) or None][
                ok
            ]
            rows += [ia, ib]
            cols += [ib, ia]
            w += [np.full(ia.size, res * np.hypot(di, dj))] * 2
        n = int(free.sum())
        g = csr_matrix(
            (np.concatenate(w), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
        )
        i, j = self.costmap.cell_of(np.asarray(xy, float)[None])[0]
        out = np.full((nx, ny), np.inf)
        if idx[i, j] < 0:
            return out
        out[free] = dijkstra(g, indices=idx[i, j])
        return out
