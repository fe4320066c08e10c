"""Exact 3-D distance transform of a *column-typed* mask from 2-D transforms.

A 2-D map extruded to a wall height (and upright boxes or cylinders voxelised on
top of it) gives an occupancy mask whose columns take only a few distinct
z-profiles: every (x, y) column is one of K types ``t`` with a 1-D profile
``P_t`` (nz,) bool, ``mask[x, y, z] = P_{T(x, y)}[z]``. The squared Euclidean
distance from a voxel centre to the nearest occupied voxel centre is separable
(Felzenszwalb & Huttenlocher 2012, "Distance transforms of sampled functions"):

    D²(x, y, z) = min_t [ E_t(x, y)² + G_t(z)² ],

where ``E_t`` is the 2-D Euclidean distance transform to the cells of type ``t``
and ``G_t(z)`` the 1-D distance to the nearest occupied layer of ``P_t``. Above an
extruded wall this is sqrt(d2² + dz²); inside it, applied to the complement, the
minimum of the 2-D interior depth and the distance to the top. The result equals
``scipy.ndimage.distance_transform_edt`` of the same voxels (both are exact
centre-to-centre distances) at the cost of K 2-D transforms and K passes over
the grid, instead of one 3-D transform.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

#: beyond this many distinct column profiles the 3-D transform is cheaper
MAX_TYPES = 24


def column_types(mask, max_types: int = MAX_TYPES):
    """Column type map and profiles of a mask, or None when it has more than ``max_types``.

    Parameters
    ----------
    mask : (nx, ny, nz) bool

    Returns
    -------
    (types, profiles) : (nx, ny) int array, (K, nz) bool array, or None
    """
    mask = np.asarray(mask, bool)
    nx, ny, nz = mask.shape
    packed = np.packbits(mask, axis=2).reshape(nx * ny, -1)
    nb = packed.shape[1]
    if nb <= 8:  # one integer key per column (fast unique)
        wide = np.zeros((nx * ny, 8), np.uint8)
        wide[:, :nb] = packed
        keys = wide.view(np.uint64).ravel()
    else:
        keys = np.ascontiguousarray(packed).view(np.dtype((np.void, nb))).ravel()
    uniq, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    if len(uniq) > max_types:
        return None
    profiles = mask.reshape(nx * ny, nz)[first]
    return inverse.reshape(nx, ny), profiles


def _layer_distance(profile) -> np.ndarray:
    """Distance (voxels) (nz,) from each layer to the nearest True layer of ``profile``."""
    idx = np.flatnonzero(profile)
    z = np.arange(len(profile))
    if idx.size == 0:
        return np.full(len(profile), np.inf)
    return np.abs(z[:, None] - idx[None, :]).min(axis=1).astype(float)


def column_signed_distance(mask, resolution: float, max_types: int = MAX_TYPES):
    """Signed distances (m) (nx, ny, nz) of a column-typed mask, or None when it is not one.

    Same convention as :class:`wbmp.perception.sdf.SignedDistanceField`: free voxels
    hold the distance to the nearest occupied centre minus half a voxel, occupied
    voxels minus (the distance to the nearest free centre minus half a voxel).
    Requires at least one occupied and one free voxel.

    Each type contributes ``E_t² + G_t²`` to every voxel at once (a 2-D array
    broadcast over the layers, in place, float32), for the distances to occupied
    and to free voxels; the grid is swept 2 K times, with no gathers.
    """
    ct = column_types(mask, max_types)
    if ct is None:
        return None
    types, profiles = ct
    nx, ny, nz = mask.shape
    # squared distances in voxels² are integers: exact in float32 (< 2**24), so the sums
    # and minima below are exact and their float64 square roots equal scipy's 3-D EDT
    e2 = [
        np.rint(ndimage.distance_transform_edt(types != t) ** 2).astype(np.float32)
        for t in range(len(profiles))
    ]
    g2 = {}  # (type, kind) -> squared layer distances (nz,) to that type's occupied / free layers
    for t, occ in enumerate(profiles):
        for kind, prof in ((0, occ), (1, ~occ)):
            if prof.any():
                g2[t, kind] = (_layer_distance(prof) ** 2).astype(np.float32)
    out = np.empty(mask.shape)
    step = max(1, CHUNK // (ny * nz))  # x rows per block: the temporaries stay in cache
    d2 = np.empty((step, ny, nz), np.float32)
    tmp = np.empty((step, ny, nz), np.float32)
    for x0 in range(0, nx, step):  # free voxels: distance to the nearest occupied centre
        sl = slice(x0, min(x0 + step, nx))
        n = sl.stop - x0
        d2[:n] = np.inf
        for (t, kind), g in g2.items():
            if kind == 0:
                np.add(e2[t][sl, :, None], g, out=tmp[:n])
                np.minimum(d2[:n], tmp[:n], out=d2[:n])
        np.sqrt(d2[:n], out=out[sl], dtype=np.float64)
    # occupied voxels (few): distance to the nearest free centre, at their indices only
    occ = np.flatnonzero(mask)
    cell, z = np.divmod(occ, nz)
    inner = np.full(occ.size, np.inf, np.float32)
    for (t, kind), g in g2.items():
        if kind == 1:
            np.minimum(inner, e2[t].ravel()[cell] + g[z], out=inner)
    flat = out.reshape(-1)
    flat[occ] = np.sqrt(inner, dtype=np.float64)
    out *= resolution  # same operations as SignedDistanceField.from_occupancy
    out -= 0.5 * resolution
    flat[occ] = -flat[occ]
    return out


#: voxels per block of :func:`column_signed_distance` (its temporaries stay in cache)
CHUNK = 1 << 15
