"""Checking the rest of the motion against the map while the robot drives.

The optimiser keeps two kinds of geometry clear of the map: the arm's and mast's
spheres in the 3-D SDF, and the base's footprint circles in the 2-D costmap of
the base's height band (:mod:`wbmp.perception.costmap`). The spheres start at
0.36 m above the floor, so a box lower than that is seen only by the footprint:
:class:`MotionCheck` checks both, and keeps the costmap up to date after every
fused frame by re-projecting the band only over the changed region (the 2-D
distance transform is then rebuilt whole: ~1 ms on a 7 × 7 m map at 5 cm).
The run hands the updated costmap (:attr:`MotionCheck.costmap`) to the world's planning
index, so that a replan's planning context reuses it instead of projecting the whole
grid again (:meth:`wbmp.planning.index.WorldIndex.map_changed`).
"""

from __future__ import annotations

import numpy as np

from wbmp.perception.costmap import BaseCostmap, band_blocked, footprint_clearance


class MotionCheck:
    """Clearance of configurations to the current map: spheres (3-D SDF) and footprint (2-D).

    Parameters
    ----------
    robot : wbmp.robot.Robot
    kin : wbmp.planning.core.kin.PlannerKinematics
    world : wbmp.perception.World
        The map being checked against (its grid and SDF change as frames are fused).

    Attributes
    ----------
    costmap : wbmp.perception.costmap.BaseCostmap
        The base costmap of the current map, kept up to date by :meth:`update` and
        :meth:`set_overlay` (rebuilt once when next read after either changed it).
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
        self._cm = None  # the costmap, built when read (None: stale)
        #: the motion whose sphere centres are cached (:meth:`clearances_along`): its ``q``
        self._fk_q, self._fk, self._fk_done = None, None, None

    @property
    def costmap(self) -> BaseCostmap:
        """The base costmap of the current map (see the class docstring)."""
        if self._cm is None:
            self._cm = self._costmap()
        return self._cm

    def _costmap(self) -> BaseCostmap:
        g = self.world.grid
        return BaseCostmap.from_blocked(self.blocked | self.overlay, g.origin[:2], g.resolution)

    def set_overlay(self, mask) -> bool:
        """OR another sensor's blocked cells (nx, ny) into the costmap; True when it changed."""
        mask = np.asarray(mask, bool)
        if np.array_equal(mask, self.overlay):
            return False
        self.overlay = mask.copy()
        self._cm = None
        return True

    def update(self, region) -> bool:
        """Re-project the band over ``region`` (a ChangedRegion of the last fused frame);
        True when the costmap changed."""
        if region is None or not region.changed or region.lo is None:
            return False
        g = self.world.grid
        n = np.array(g.shape[:2])
        i0 = np.clip(np.floor((region.lo[:2] - g.origin[:2]) / g.resolution).astype(int) - 1, 0, n)
        i1 = np.clip(np.ceil((region.hi[:2] - g.origin[:2]) / g.resolution).astype(int) + 1, 0, n)
        sl = (slice(i0[0], i1[0]), slice(i0[1], i1[1]))
        new = band_blocked(g, self.world.unknown_as, sl)
        if np.array_equal(new, self.blocked[sl]):
            return False
        self.blocked[sl] = new
        self._cm = None
        return True

    def clearances(self, Q) -> tuple[np.ndarray, np.ndarray]:
        """Clearance (K,) in m of each row of Q (K, 9) and whether the base is closest (K,)
        (else a sphere of the arm or mast in the SDF)."""
        Q = np.atleast_2d(Q)
        return self._clearances(Q, self.kin.sphere_centres_batch(Q))

    def clearances_along(self, traj, rows) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`clearances` of the samples ``rows`` (K,) of ``traj`` (its ``q`` (N, 9)).

        The sphere centres of each sample are computed once per motion (the map changes
        from frame to frame, the motion's forward kinematics do not): a frame's check only
        computes those of samples no earlier frame checked. Each sample's centres are
        those of :meth:`clearances` bit for bit (one CasADi function per sample)."""
        Q = np.asarray(traj.q)
        rows = np.asarray(rows, int)
        if Q is not self._fk_q:
            S = len(self.radii)
            self._fk_q, self._fk = Q, np.zeros((len(Q), S, 3))
            self._fk_done = np.zeros(len(Q), bool)
        todo = rows[~self._fk_done[rows]]
        if len(todo):
            self._fk[todo] = self.kin.sphere_centres_batch(Q[todo])
            self._fk_done[todo] = True
        return self._clearances(Q[rows], self._fk[rows])

    def _clearances(self, Q, C) -> tuple[np.ndarray, np.ndarray]:
        """Clearances (K,) of Q (K, 9) whose sphere centres are C (K, S, 3), base closest (K,)."""
        d = self.world.sdf.query(C.reshape(-1, 3)).reshape(C.shape[:2]) - self.radii[None, :]
        arm = d.min(axis=1)
        base = footprint_clearance(self.costmap, self.circles, Q[:, :3])
        return np.minimum(arm, base), base < arm

    def clearance(self, Q) -> tuple[float, int, str]:
        """Smallest clearance (m) over Q (K, 9), the row where it occurs and what is closest
        (``"arm"``: a sphere in the SDF, ``"base"``: the footprint in the costmap)."""
        if len(Q) == 0:
            return np.inf, -1, ""
        per, base = self.clearances(Q)
        i = int(np.argmin(per))
        return float(per[i]), i, ("base" if base[i] else "arm")
