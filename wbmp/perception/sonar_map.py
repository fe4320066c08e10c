"""Sonar evidence in the base's height band: each cone carves free space and marks its arc.

A reading ``r`` says: nothing inside the cone is nearer than ``r``, and something
is at distance ``r`` somewhere in the cone -- where across the beam, it cannot
tell. Moravec & Elfes [1] turn this into two regions of an occupancy grid: the
cone's inside up to the echo is probably empty, the spherical cap at the echo's
range probably occupied. This module keeps that evidence in log-odds for the
voxels of the base's height band (the layers of the run's occupancy grid whose
centres lie in ``z_band``, so its columns are the base costmap's cells) and
projects it to a 2-D blocked mask (a column is blocked when one of its band
voxels is sonar-occupied), which the run ORs into the base costmap.

Per reading (``h`` = half a voxel's diagonal, ``δ = asin(h / dist)`` a voxel's
angular radius seen from the sensor):

- **free** (``l_miss``): voxels wholly inside the cone (``angle + δ <= half-angle``)
  and wholly between ``min_range`` and the echo minus :data:`FREE_MARGIN`
  (``min_range <= dist - h``, ``dist + h <= r - FREE_MARGIN``); with no echo, up to
  ``max_range``. A voxel the cone only partly covers (the floor side of the
  band near the robot, below the cone's lower edge) is not touched: the sonar
  says nothing about a box lower than its beam.
- **arc** (``l_hit``): every voxel the cap at the echo's range passes through
  (``|dist - r| <= h``, ``angle - δ <= half-angle``). We mark the whole cap with the
  same weight: Moravec & Elfes' angular fall-off across the beam is left out, so
  that one reading blocks the whole cap (hit-dominant, as the run's Kinect model:
  the robot avoids what it has heard once); readings from other poses carve the
  cap's empty part away again.

**Echoes the map explains mark nothing.** When the robot's occupancy grid or the
sonar evidence itself already holds an occupied voxel on the cap (within
``h +`` :data:`FREE_MARGIN` of the range, at any height of the cone), the reading
only carves its cone: the echo is the known wall or table, and the rest of the
cap is the empty space beside it. (A wall seen obliquely fills a cap with phantom
obstacles up to half the range in front of it: in the bundled rooms, marking
every cap left no base route to the goal; and the corner sonars, hearing the end
of a box the front ones had marked, spread phantoms round the base's corners
until no turn was left.) This is Moravec & Elfes' rule that the occupied evidence
of an arc goes to the cells not known otherwise, taken to its limit: an
unexplained echo (a new obstacle, or one the map never saw) marks its whole cap.
It relies on the map's *occupied* voxels only (its free ones may be stale: the
box on the floor appeared where the map says free).

Hits win over misses within one reading. Misses (p = :data:`P_MISS`) are strong
because a sonar's false arc is common and its free cone reliable; a cap voxel seen
once (p = :data:`P_HIT`) is freed by two readings that see through it.

[1] H. Moravec, A. Elfes, "High resolution maps from wide angle sonar", IEEE ICRA 1985;
    A. Elfes, "Sonar-based real-world mapping and navigation", IEEE J. Robotics and
    Automation 3(3), 1987.
"""

from __future__ import annotations

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.occupancy import logit
from wbmp.perception.sonar import SonarModel

#: free space ends this far before the echo, m (3 σ of the range noise, plus 2 cm)
FREE_MARGIN = 0.05
#: echoes farther than this (m) carve their cone but mark no arc: a far cap is wide (±0.39 m
#: at 1.5 m) and mostly empty space beside the surface that echoed, and the base costmap
#: guards the next stretch of motion (a stop from 1 m/s takes 0.2 m)
MARK_RANGE = 1.5
#: sensor model of one reading's cap (hit) and cone (miss), as probabilities
P_HIT, P_MISS = 0.9, 0.3
#: clamping and threshold (OctoMap's clamping, map_server's occupied threshold)
P_MIN, P_MAX, P_OCC = 0.12, 0.97, 0.65


class SonarBand:
    """Log-odds sonar evidence (nx, ny, nb) on the band layers of an occupancy grid.

    Parameters
    ----------
    origin : (3,) array
        World min corner of the grid, m.
    resolution : float
        Voxel edge, m.
    shape : (3,) ints
        The grid's (nx, ny, nz).
    z_band : (2,) floats
        Height band of the base, m: layers whose centres lie in it are kept.
    """

    def __init__(self, origin, resolution, shape, z_band):
        self.origin = np.asarray(origin, float).reshape(3)
        self.resolution = float(resolution)
        nx, ny, nz = (int(s) for s in shape)
        zc = self.origin[2] + (np.arange(nz) + 0.5) * self.resolution
        self.layers = np.flatnonzero((zc >= z_band[0]) & (zc <= z_band[1]))
        if len(self.layers) == 0:
            raise InputError(f"z_band {tuple(z_band)} holds no layer of the grid")
        self.zc = zc[self.layers]
        self.logodds = np.zeros((nx, ny, len(self.layers)), np.float32)
        self.l_hit, self.l_miss = logit(P_HIT), logit(P_MISS)
        self.l_min, self.l_max, self.l_occ = logit(P_MIN), logit(P_MAX), logit(P_OCC)

    @classmethod
    def for_grid(cls, grid, z_band) -> SonarBand:
        """A band for an :class:`~wbmp.perception.occupancy.OccupancyGrid`'s voxels."""
        return cls(grid.origin, grid.resolution, grid.logodds.shape, z_band)

    def blocked(self) -> np.ndarray:
        """Bool (nx, ny): columns with a sonar-occupied band voxel."""
        return (self.logodds > self.l_occ).any(axis=2)

    def occupied(self) -> np.ndarray:
        """Bool (nx, ny, nb) sonar-occupied band voxels."""
        return self.logodds > self.l_occ

    def _geometry(self, o, a, half, reach, zc, layers):
        """Window and polar coordinates of the voxels of the cone to ``reach`` m.

        ``zc`` (nz,) are the centre heights of ``layers`` (nz,) grid layer indices.
        Returns ((sx, sy, ks), dist, ang, delta): two slices of the x/y axes, indices
        into ``layers``, the distance (m), angle to the axis and angular radius (rad)
        of each voxel (nx', ny', nk').
        """
        disc = o + reach * np.cos(half) * a
        ext = reach * np.sin(half) * np.sqrt(np.clip(1.0 - a * a, 0.0, 1.0))
        pts = np.stack([o, o + reach * a, disc - ext, disc + ext])
        res = self.resolution
        lo = np.floor((pts.min(0) - self.origin) / res).astype(int) - 1
        hi = np.ceil((pts.max(0) - self.origin) / res).astype(int) + 1
        n = self.logodds.shape
        i0, i1 = np.clip(lo[:2], 0, n[:2]), np.clip(hi[:2], 0, n[:2])
        ks = np.flatnonzero((layers >= lo[2]) & (layers < hi[2]))
        x = self.origin[0] + (np.arange(i0[0], i1[0]) + 0.5) * res - o[0]
        y = self.origin[1] + (np.arange(i0[1], i1[1]) + 0.5) * res - o[1]
        z = zc[ks] - o[2]
        W = np.stack(np.broadcast_arrays(x[:, None, None], y[None, :, None], z[None, None, :]))
        dist = np.sqrt((W * W).sum(axis=0))
        h = 0.5 * np.sqrt(3.0) * res
        with np.errstate(invalid="ignore", divide="ignore"):
            ang = np.arccos(np.clip(np.tensordot(a, W, axes=1) / dist, -1.0, 1.0))
            delta = np.arcsin(np.clip(h / dist, 0.0, 1.0))
        ang = np.where(dist > 1e-9, ang, 0.0)
        delta = np.where(dist > 1e-9, delta, np.pi / 2)
        return (slice(i0[0], i1[0]), slice(i0[1], i1[1]), ks), dist, ang, delta

    def regions(self, origin, axis, reading: float, model: SonarModel):
        """(window, free, arc) of one reading: the window's slices and two bool masks on it.

        ``reading`` in m, ``inf`` for no echo; see the module docstring for the rule.
        """
        half = model.half_angle
        o = np.asarray(origin, float)
        a = np.asarray(axis, float) / np.linalg.norm(axis)
        echo = bool(np.isfinite(reading))
        h = 0.5 * np.sqrt(3.0) * self.resolution
        reach = (float(reading) + h) if echo else float(model.max_range)
        win, dist, ang, delta = self._geometry(o, a, half, reach, self.zc, self.layers)
        end = (float(reading) - FREE_MARGIN) if echo else float(model.max_range)
        free = (ang + delta <= half) & (dist - h >= model.min_range) & (dist + h <= end)
        arc = np.zeros_like(free)
        if echo and float(reading) <= MARK_RANGE:
            arc = (np.abs(dist - float(reading)) <= h) & (ang - delta <= half)
        return win, free & ~arc, arc

    def explained(self, grid, origin, axis, reading: float, model: SonarModel) -> bool:
        """True when an occupied voxel of ``grid`` (the whole height of the grid) or of the
        band's own sonar evidence lies on the reading's cap, within ``h + FREE_MARGIN`` of
        its range: the map already holds what echoed."""
        if not np.isfinite(reading):
            return False
        half = model.half_angle
        o = np.asarray(origin, float)
        a = np.asarray(axis, float) / np.linalg.norm(axis)
        h = 0.5 * np.sqrt(3.0) * self.resolution
        tol = h + FREE_MARGIN
        zc = grid.axis_centres(2)
        layers = np.arange(len(zc))
        (sx, sy, ks), dist, ang, delta = self._geometry(o, a, half, reading + tol, zc, layers)
        cap = (np.abs(dist - float(reading)) <= tol) & (ang - delta <= half)
        if not cap.any():
            return False
        occ = grid.logodds[sx, sy][:, :, ks] > grid.l_occ
        if (occ & cap).any():
            return True
        (sx, sy, ks), dist, ang, delta = self._geometry(
            o, a, half, reading + tol, self.zc, self.layers
        )
        cap = (np.abs(dist - float(reading)) <= tol) & (ang - delta <= half)
        return bool((cap & (self.logodds[sx, sy][:, :, ks] > self.l_occ)).any())

    def insert(self, origin, axis, reading: float, model: SonarModel, grid=None) -> bool:
        """Update the band with one reading (m, ``inf`` for no echo) of a sensor at
        ``origin`` (3,) m looking along ``axis`` (3,).

        With ``grid`` (the robot's occupancy grid), an echo the grid explains
        (:meth:`explained`) carves its cone but marks no arc. Returns True when the
        arc was marked.
        """
        (sx, sy, ks), free, arc = self.regions(origin, axis, reading, model)
        if arc.any() and grid is not None and self.explained(grid, origin, axis, reading, model):
            arc[:] = False
        if len(ks) == 0 or free.size == 0:
            return False
        sub = self.logodds[sx, sy][:, :, ks]
        sub[free] += self.l_miss
        sub[arc] += self.l_hit
        np.clip(sub, self.l_min, self.l_max, out=sub)
        view = self.logodds[sx, sy]
        view[:, :, ks] = sub
        return bool(arc.any())
