"""A range-dependent inverse sensor model for Kinect frames fused during a run.

A structured-light Kinect measures disparity; its depth error grows with the square
of the depth, ``sigma_Z = c1 * sigma_d * Z^2`` (Khoshelham & Elberink [1]:
1.4 mm at 1 m, 1.3 cm at 3 m, 2.3 cm at 4 m), and the disparity is quantised in steps
of ``c1 * Z^2`` (2.6 cm at 3 m). A fixed hit rule ("one return marks its voxel
occupied") trusts a return from 4 m as much as one from 1 m. This model weighs each
piece of evidence by how well a return at its depth pins a voxel of edge ``r``:

**Hit.** With the return's error ``e ~ N(0, s(Z)^2)``,
``s^2 = sigma_Z^2 + (c1 Z^2)^2 / 12`` (noise and quantisation), and the return
anywhere in its voxel (uniform), the probability that the true surface lies in the
same voxel along the ray is

``P_in(Z) = (s / r) (2 G(r / s) - r / s - 2 phi(0))``,  ``G(x) = x Phi(x) + phi(x)``

(the average over the voxel of ``Phi((r/2 - u)/s) - Phi((-r/2 - u)/s)``; 0.97 at 1 m,
0.76 at 3 m, 0.59 at 4 m for 5 cm voxels). A hit's evidence is the likelihood ratio of
"the surface is in this voxel" (the return lands in it with probability ``P_in``)
against "it is in a neighbour along the ray" (the return strays into this voxel with
probability ``(1 - P_in) / 2``), capped at the near-range hit probability ``p_hit``:

``l_hit(Z) = min(log(2 P_in / (1 - P_in)), logit(p_hit))``

(3.5 at 1-1.5 m, 2.8 at 2 m, 1.9 at 3 m, 1.1 at 4 m). One hit up to 2 m turns even a
voxel clamped free (``logit(0.12)``) occupied (a box seen once at 1 m is avoided); a
voxel the map holds free needs two consistent hits from 2.5-3.5 m and three from 4 m,
so noise seen from far does not close a door the map has seen open, and the misses of
the frames in between (from other poses, closer) clear it first.

**Miss.** A voxel crossed by the ray has its far edge at least ``r/2`` in front of
the return; the probability that the surface is really beyond it is
``w(Z) = 1 - 2 Phi(-(r/2) / s(Z))`` (the chance it lies in front, counted against),
evaluated at the voxel's own depth (a bound: the return is at least as far):
``l_miss(Z) = logit(1/2 - (1/2 - p_miss) w(Z))``: the full ``logit(p_miss)`` up to 2 m,
0.91 of it at 3 m, 0.65 at 4 m.

**What the map holds.** Log-odds stay clamped to the grid's ``[l_min, l_max]``
(OctoMap's clamping [2]): a voxel known free or occupied needs a run of contrary
evidence, which far returns give in small steps.

**Shadow.** The shadow behind a return (the unseen back of an object that appeared,
:mod:`wbmp.perception.shadow`) is cast only behind *new* surfaces: a return whose hit
turns its voxel occupied, and whose voxel lies farther than ``2 s(Z) + r`` from every
obstacle of the map's SDF before the frame (the return may lie ``2 s`` in front of or
behind the true surface). A return on a known surface (a wall, a table seen before)
casts none: its back was either seen or lies in the known object; casting it anyway
grows every known jamb, frame after frame, into the space behind it (a door seen
obliquely from 3-4 m loses a further voxel of the base's clearance through it).
The shadow depth itself is an object-thickness prior, not a noise figure: it is
kept as the caller gives it.

[1] K. Khoshelham, S. O. Elberink, "Accuracy and resolution of Kinect depth data for
    indoor mapping applications", Sensors 12(2), 2012.
[2] A. Hornung et al., "OctoMap: an efficient probabilistic 3D mapping framework based
    on octrees", Autonomous Robots 34(3), 2013.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy.special import ndtr

from wbmp.errors import InputError
from wbmp.perception.camera import KinectNoise
from wbmp.perception.projective import SHADOW_MARGIN, frame_pixels

#: depth table step (m) and reach (m) of the per-depth log-odds tables
TABLE_STEP, TABLE_MAX = 0.005, 12.0
_PHI0 = 1.0 / np.sqrt(2.0 * np.pi)


def _logit(p):
    return np.log(p / (1.0 - p))


@dataclass(frozen=True)
class RangeSensorModel:
    """Inverse sensor model of a Kinect return whose weight falls with depth (module docstring).

    Parameters
    ----------
    p_hit : float
        Cap of a hit's evidence, as a probability (the near-range limit), in (0.5, 1).
    p_miss : float
        Occupancy probability of a voxel a ray surely crossed (near-range limit), in (0, 0.5).
    noise : KinectNoise
        The depth noise the weights follow (``c1``, ``sigma_d``, quantisation).
    known_shadow : bool
        Cast the shadow only behind new surfaces (True) or behind every return.
    """

    p_hit: float = 0.97
    p_miss: float = 0.4
    noise: KinectNoise = field(default_factory=KinectNoise)
    known_shadow: bool = True

    def __post_init__(self):
        if not 0.5 < self.p_hit < 1.0:
            raise InputError(f"sensor model p_hit must be in (0.5, 1), got {self.p_hit}")
        if not 0.0 < self.p_miss < 0.5:
            raise InputError(f"sensor model p_miss must be in (0, 0.5), got {self.p_miss}")

    def sigma(self, z) -> np.ndarray:
        """Depth error (m) at optical depth ``z`` (m): noise and quantisation, ``s(Z)``."""
        z = np.asarray(z, float)
        q = self.noise.c1 * z**2 if self.noise.quantise else 0.0
        return np.sqrt(self.noise.sigma_z(z) ** 2 + q**2 / 12.0)

    def p_in_voxel(self, z, res: float) -> np.ndarray:
        """``P_in(Z)``: probability that the surface lies in the return's voxel (edge ``res`` m)."""
        s = np.maximum(self.sigma(z), 1e-9)
        x = res / s
        g = x * ndtr(x) + _PHI0 * np.exp(-0.5 * x**2)
        return np.clip((2.0 * g - x - 2.0 * _PHI0) / x, 0.5, 1.0)

    def hit_logodds(self, z, res: float) -> np.ndarray:
        """Log-odds added to a voxel holding a return at optical depth ``z`` (m)."""
        p = np.minimum(self.p_in_voxel(z, res), 1.0 - 1e-12)
        return np.minimum(np.log(2.0 * p / (1.0 - p)), _logit(self.p_hit))

    def miss_logodds(self, z, res: float) -> np.ndarray:
        """Log-odds added to a voxel at optical depth ``z`` (m) a ray crossed (negative)."""
        w = 1.0 - 2.0 * ndtr(-0.5 * res / np.maximum(self.sigma(z), 1e-9))
        return _logit(0.5 - (0.5 - self.p_miss) * w)

    def tables(self, res: float):
        """(hit, miss, near) float32 tables (n,) over depths ``0, TABLE_STEP, ...`` (m):
        the hit and miss log-odds and the distance ``2 s(Z) + res`` (m) within which a
        return lies on a known surface."""
        return _tables(self, float(res))


@lru_cache(maxsize=8)
def _tables(model: RangeSensorModel, res: float):
    z = np.arange(0.0, TABLE_MAX + TABLE_STEP, TABLE_STEP)
    return (
        model.hit_logodds(z, res).astype(np.float32),
        model.miss_logodds(z, res).astype(np.float32),
        (2.0 * model.sigma(z) + res).astype(np.float32),
    )


def _lookup(table, z):
    i = np.clip(np.rint(z / TABLE_STEP), 0, len(table) - 1).astype(np.int64)
    return table[i]


def voxel_depth(grid, flat, T) -> np.ndarray:
    """Optical-axis depth (m, float64 (N,)) of the centres of the flat voxel indices ``flat``.

    ``T`` (4, 4) is the optical frame's pose in world.
    """
    nx, ny, nz = grid.shape
    flat = np.asarray(flat, np.int64)
    i, rest = np.divmod(flat, ny * nz)
    j, k = np.divmod(rest, nz)
    T = np.asarray(T, float)
    axis = T[:3, 2]
    res = grid.resolution
    z0 = float((grid.origin + 0.5 * res - T[:3, 3]) @ axis)
    return z0 + res * (i * axis[0] + j * axis[1] + k * axis[2])


def new_surface(grid, sdf_values, depth, intr, T, floor_height, model, pixels=None) -> np.ndarray:
    """Bool (H, W): pixels whose return puts a new surface into the map.

    A return at optical depth ``Z`` is new when its hit turns its voxel occupied
    (``l + l_hit(Z) > l_occ``: a far return that does not mark its voxel yet casts no
    shadow either) and its voxel lies farther than ``2 s(Z) + res`` from every obstacle
    the map already holds (``sdf_values`` (nx, ny, nz) m, the map's SDF before the
    frame: the return may lie ``2 s`` in front of or behind the true surface). Only the
    returns of new surfaces cast a shadow (module docstring). ``T`` (4, 4): the optical
    frame in world. ``pixels``: :func:`wbmp.perception.projective.frame_pixels` of this
    frame, when already computed.
    """
    px = pixels if pixels is not None else frame_pixels(grid, depth, intr, T, floor_height)
    d, flat, inside = px.d, px.flat, px.hit
    f = flat[inside]
    z = d[inside]
    hit_t, _, tol_t = model.tables(grid.resolution)
    marks = grid.logodds.reshape(-1)[f] + _lookup(hit_t, z) > np.float32(grid.l_occ)
    far = np.asarray(sdf_values).reshape(-1)[f] > _lookup(tol_t, z)
    out = np.zeros(d.shape, bool)
    out[inside] = marks & far
    return out


def apply_frame_ranged(grid, fv, T, model: RangeSensorModel) -> None:
    """Update ``grid.logodds`` with one frame's voxels (a FrameVoxels) by the range model.

    Shadow (raised to ``l_occ + SHADOW_MARGIN``), then misses and hits, each weighted by
    its voxel's optical depth (``T`` (4, 4): the optical frame in world); clamped to the
    grid's ``[l_min, l_max]`` on the touched voxels.
    """
    hit_t, miss_t, _ = model.tables(grid.resolution)
    lo = grid.logodds.reshape(-1)
    if len(fv.shadow):
        lo[fv.shadow] = np.maximum(lo[fv.shadow], np.float32(grid.l_occ + SHADOW_MARGIN))
    if len(fv.miss):
        lo[fv.miss] += _lookup(miss_t, voxel_depth(grid, fv.miss, T))
    if len(fv.hit):
        lo[fv.hit] += _lookup(hit_t, voxel_depth(grid, fv.hit, T))
    idx = fv.touched
    lo[idx] = np.clip(lo[idx], grid.l_min, grid.l_max)
