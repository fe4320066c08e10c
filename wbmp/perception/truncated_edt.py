"""Exact squared Euclidean distance transform truncated at a few voxels.

The squared EDT is separable [1]: ``d²(p) = min_q |p - q|²`` over feature voxels
``q`` is computed by three 1-D passes, each taking ``min_o g(p + o e_a) + o²``
over offsets ``o`` along one axis. When only distances up to ``r`` voxels
matter, every axis component of the minimising offset is at most ``r`` in
magnitude, so each pass needs the ``2 r + 1`` offsets ``-r..r`` only: ``3 (2 r)``
shifted ``minimum`` operations on small integer arrays, and the result is exact
wherever the true distance is ``<= r``; elsewhere it is ``> r²`` (reported as the
cap ``r² + 1``). For the 0.3 m truncation at 5 cm voxels ``r = 7``.

Each pass also shrinks the box it writes: the first pass is needed on the
output box along its own axis only, the next two on ever smaller boxes.

[1] P. F. Felzenszwalb, D. P. Huttenlocher, "Distance transforms of sampled
    functions", Theory of Computing 8, 2012 (separability of the squared EDT).
"""

from __future__ import annotations

import numpy as np


def truncated_sq_edt(feature, lo, hi, r: int) -> np.ndarray:
    """Squared voxel distance of each voxel of the box ``[lo, hi)`` to the nearest feature.

    Parameters
    ----------
    feature : bool ndarray (nx, ny, nz)
        Feature voxels (distance 0). Voxels outside the array are not features.
    lo, hi : (3,) ints
        Output box inside ``feature``; features farther than ``r`` from it are
        irrelevant, so ``feature`` need only cover the box padded by ``r``.
    r : int
        Largest distance (voxels) that must be exact, ``1 <= r <= 11`` (the
        squares and sums stay below 256).

    Returns
    -------
    ndarray uint8 (hi - lo)
        Squared distances, exact where ``<= r²``, else ``r² + 1``.
    """
    if not 1 <= r <= 11:
        raise ValueError(f"r must be in [1, 11], got {r}")
    cap = r * r + 1
    g = np.where(feature, np.uint8(0), np.uint8(cap))
    off = np.zeros(3, int)  # index of g's first element in feature coordinates
    for axis in (2, 1, 0):
        g = _pass(g, axis, int(lo[axis]) - off[axis], int(hi[axis]) - off[axis], r)
        off[axis] = lo[axis]
    return g


def _pass(g, axis: int, a: int, b: int, r: int) -> np.ndarray:
    """One 1-D pass along ``axis``: output ``[a, b)`` of ``min_o g[i + o] + o²``, ``|o| <= r``."""
    n = g.shape[axis]

    def take(i0, i1):
        sl = [slice(None)] * 3
        sl[axis] = slice(i0, i1)
        return tuple(sl)

    out = g[take(a, b)].copy()
    m = b - a
    for o in range(1, r + 1):
        o2 = np.uint8(o * o)
        for s in (o, -o):
            # out[i] <- g[i + s] for output rows i in [a, b) with 0 <= i + s < n
            i0, i1 = max(a, -s), min(b, n - s)
            if i1 <= i0:
                continue
            dst = out[take(i0 - a, i1 - a)]
            np.minimum(dst, g[take(i0 + s, i1 + s)] + o2, out=dst)
    assert out.shape[axis] == m
    return out


def clipped_signed_box(mask, lo, hi, res: float, trunc: float) -> np.ndarray:
    """SDF values (m) of the box ``[lo, hi)`` of ``mask``, clipped to ``[-trunc, trunc]``.

    Same sign and half-voxel convention as
    :meth:`wbmp.perception.sdf.SignedDistanceField.from_occupancy` (bit-identical
    values after clipping, tested): a free voxel stores ``d_out * res - res / 2``,
    an obstacle voxel ``-(d_in * res - res / 2)``.

    Parameters
    ----------
    mask : bool ndarray (nx, ny, nz)
        Obstacles; must cover the box padded by ``ceil(trunc / res + 0.5)`` voxels
        (or reach the grid border there).
    lo, hi : (3,) ints
        Box inside ``mask``.
    res, trunc : float
        Voxel edge and truncation, m.

    Returns
    -------
    ndarray float64 (hi - lo)
    """
    r = reach(res, trunc)
    sl = tuple(slice(int(a), int(b)) for a, b in zip(lo, hi, strict=True))
    inner = mask[sl]
    out = np.full(inner.shape, trunc)
    if mask.any() and not inner.all():
        d2 = truncated_sq_edt(mask, lo, hi, r)
        free = ~inner
        out[free] = np.sqrt(d2[free].astype(float)) * res - 0.5 * res
    if inner.any():
        if not mask.all():
            d2 = truncated_sq_edt(~mask, lo, hi, r)
            out[inner] = -(np.sqrt(d2[inner].astype(float)) * res - 0.5 * res)
        else:
            out[inner] = -trunc
    return np.clip(out, -trunc, trunc, out=out)


def reach(res: float, trunc: float) -> int:
    """Voxels beyond which the clipped field no longer changes: ``ceil(trunc / res + 0.5)``."""
    return int(np.ceil(trunc / res + 0.5 - 1e-9))
