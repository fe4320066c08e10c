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

    Columns of one type ``t`` share their profile, so their values are computed
    together as an (n_t, U_t) array over the type's distinct layers (layers whose
    per-type distances ``G`` and occupancy bit are equal give equal values), then
    written as whole columns.
    """
    ct = column_types(mask, max_types)
    if ct is None:
        return None
    types, profiles = ct
    nx, ny, nz = mask.shape
    K = len(profiles)
    g_occ = np.stack([_layer_distance(p) for p in profiles])  # (K, nz)
    g_free = np.stack([_layer_distance(~p) for p in profiles])
    flat = types.ravel()
    # squared 2-D distances are integers (voxels²): rounded, the sums below are exact and
    # their square roots equal scipy's 3-D EDT bit for bit
    e2 = [np.rint(ndimage.distance_transform_edt(types != t) ** 2).ravel() for t in range(K)]
    out = np.empty((nx * ny, nz))
    for t in range(K):
        idx = np.flatnonzero(flat == t)
        occ = profiles[t]
        g = np.where(occ[None, :], g_free, g_occ)  # (K, nz): distance to the other kind
        sig = np.vstack([np.where(np.isinf(g), -1.0, g), occ[None, :]])
        _, first, inv = np.unique(sig, axis=1, return_index=True, return_inverse=True)
        gu, occ_u = g[:, first], occ[first]
        inv = np.asarray(inv).ravel()
        step = max(256, CHUNK // first.size)  # rows per chunk: temporaries stay in cache
        for c0 in range(0, idx.size, step):
            rows = idx[c0 : c0 + step]
            out[rows] = _column_values(rows, e2, gu, occ_u, resolution)[:, inv]
    return out.reshape(nx, ny, nz)


#: elements per temporary array of :func:`_column_values` (cache-sized)
CHUNK = 1 << 15


def _column_values(rows, e2, gu, occ_u, resolution) -> np.ndarray:
    """Signed values (len(rows), U) of flat cells ``rows`` over a type's distinct layers."""
    best = np.full((rows.size, gu.shape[1]), np.inf)
    for t2 in range(gu.shape[0]):
        fin = np.isfinite(gu[t2])
        if fin.any():
            cand = e2[t2][rows][:, None] + gu[t2, fin][None, :] ** 2
            best[:, fin] = np.minimum(best[:, fin], cand)
    root = np.sqrt(best)
    half = 0.5 * resolution  # same operations as SignedDistanceField.from_occupancy
    return np.where(occ_u[None, :], -root * resolution + half, root * resolution - half)
