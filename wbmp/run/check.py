"""Checking the rest of the motion against the map while the robot drives.

The optimiser keeps two kinds of geometry clear of the map: the arm's and mast's
spheres in the 3-D SDF, and the base's footprint circles in the 2-D costmap of
the base's height band (:mod:`wbmp.planning.core.costmap`). The spheres start at
0.36 m above the floor, so a box lower than that is seen only by the footprint:
:class:`MotionCheck` checks both, and keeps the costmap up to date after every
fused frame by re-projecting the band only over the changed region (the 2-D
distance transform is then rebuilt whole: ~1 ms on a 7 × 7 m map at 5 cm).
The updated costmap is stored as ``world.costmap``, so that a replan's planning
context reuses it instead of projecting the whole grid again
(:func:`wbmp.planning.planner.world_index`).
"""

from __future__ import annotations

import numpy as np

from wbmp.planning.core.costmap import BaseCostmap, footprint_clearance

#: the base's height band of the costmap, m (as :meth:`BaseCostmap.from_mask3d`)
Z_BAND = (0.03, 0.50)


def band_blocked(grid, unknown_as: str, sl=(slice(None), slice(None))) -> np.ndarray:
    """Blocked cells (bool, the xy slice ``sl`` of the grid) of the base band.

    The same rule as ``BaseCostmap.from_mask3d(sdf_mask(grid, unknown_as))``: a column
    is blocked when one voxel of the band counts as an obstacle (``unknown_as`` above
    the floor layer, known-occupied below it).
    """
    from wbmp.perception.world import FLOOR_HEIGHT

    zc = grid.axis_centres(2)
    band = (zc >= Z_BAND[0]) & (zc <= Z_BAND[1])
    lo = grid.logodds[sl[0], sl[1]][:, :, band]
    low = zc[band] < FLOOR_HEIGHT
    if unknown_as == "occupied":
        occ = lo >= grid.l_free
        occ[:, :, low] = lo[:, :, low] > grid.l_occ
    else:
        occ = lo > grid.l_occ
    return occ.any(axis=2)


class MotionCheck:
    """Clearance of configurations to the current map: spheres (3-D SDF) and footprint (2-D).

    Parameters
    ----------
    robot : wbmp.robot.Robot
    kin : wbmp.planning.core.kin.PlannerKinematics
    world : wbmp.perception.World
        Its ``costmap`` is (re)built here and kept up to date by :meth:`update`.
    """

    def __init__(self, robot, kin, world):
        self.kin = kin
        self.radii = np.asarray(robot.sphere_radii, float)
        self.circles = np.asarray(robot.footprint_circles, float)
        self.world = world
        g = world.grid
        self.blocked = band_blocked(g, world.unknown_as)
        #: blocked cells (nx, ny) of another sensor ORed into the costmap (the sonar ring's)
        self.overlay = np.zeros_like(self.blocked)
        self._rebuild()

    def _rebuild(self) -> None:
        g = self.world.grid
        mask = self.blocked | self.overlay
        self.world.costmap = BaseCostmap.from_blocked(mask, g.origin[:2], g.resolution)

    def set_overlay(self, mask) -> bool:
        """OR another sensor's blocked cells (nx, ny) into the costmap; True when it changed."""
        mask = np.asarray(mask, bool)
        if np.array_equal(mask, self.overlay):
            return False
        self.overlay = mask.copy()
        self._rebuild()
        return True

    def update(self, region) -> None:
        """Re-project the band over ``region`` (a ChangedRegion of the last fused frame)."""
        if region is None or not region.changed or region.lo is None:
            return
        g = self.world.grid
        n = np.array(g.shape[:2])
        i0 = np.clip(np.floor((region.lo[:2] - g.origin[:2]) / g.resolution).astype(int) - 1, 0, n)
        i1 = np.clip(np.ceil((region.hi[:2] - g.origin[:2]) / g.resolution).astype(int) + 1, 0, n)
        sl = (slice(i0[0], i1[0]), slice(i0[1], i1[1]))
        new = band_blocked(g, self.world.unknown_as, sl)
        if np.array_equal(new, self.blocked[sl]):
            return
        self.blocked[sl] = new
        self._rebuild()

    def clearances(self, Q) -> tuple[np.ndarray, np.ndarray]:
        """Clearance (K,) in m of each row of Q (K, 9) and whether the base is closest (K,)
        (else a sphere of the arm or mast in the SDF)."""
        Q = np.atleast_2d(Q)
        C = self.kin.sphere_centres_batch(Q)  # (K, S, 3)
        d = self.world.sdf.query(C.reshape(-1, 3)).reshape(C.shape[:2]) - self.radii[None, :]
        arm = d.min(axis=1)
        base = footprint_clearance(self.world.costmap, self.circles, Q[:, :3])
        return np.minimum(arm, base), base < arm

    def clearance(self, Q) -> tuple[float, int, str]:
        """Smallest clearance (m) over Q (K, 9), the row where it occurs and what is closest
        (``"arm"``: a sphere in the SDF, ``"base"``: the footprint in the costmap)."""
        if len(Q) == 0:
            return np.inf, -1, ""
        per, base = self.clearances(Q)
        i = int(np.argmin(per))
        return float(per[i]), i, ("base" if base[i] else "arm")
