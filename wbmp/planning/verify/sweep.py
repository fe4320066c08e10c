"""The dense sweep of the motion verifier: exact distances where they matter, bounds elsewhere.

For M dense samples and G collision geometries the sweep finds the exact
smallest distance to the map, to the true obstacles and between robot bodies,
with as few exact (coal) queries as the bounds allow:

1. all placements at once (:class:`~wbmp.planning.verify.batch_fk.BatchKinematics`)
   and, per geometry and step, a certified bound on how far any of its points
   moved (:func:`~wbmp.planning.verify.batch_fk.displacement_bound`);
2. a broad-phase lower bound for every (sample, geometry) in one array query:
   the voxel distance transform at the geometry origin (map) or the primitives'
   bounding spheres (truth), less the geometry's bounding radius; for the self
   pairs the "geometry" is a pair, its bound the gap between the two bounding
   spheres and its travel that of one body in the frame of the other;
3. per geometry, samples in order: a sample whose lower bound is at least the
   smallest exact distance found so far (``best``) cannot hold the minimum and
   is skipped; otherwise coal measures it and the samples that follow are skipped
   while ``d - travel >= best`` (a distance changes by at most the travel of the
   points of the body; Lipschitz bound).

``best`` is seeded with the exact distance at each geometry's smallest lower
bound, so it starts near the minimum and the skipping is effective from the
first sample. Every value below the final minimum is measured, so the minimum
is exact (up to :data:`EPS`). Once a contact is found, every (sample, geometry)
whose bound allows contact is measured too: a penetration depth has no
Lipschitz bound, and the deepest one is the minimum reported.
"""

from __future__ import annotations

import numpy as np

#: travel (m) below which two distances count as equal (round-off of the bounds)
EPS = 1e-9

#: farthest a point of a voxel is from its centre, in voxels
_HALF_DIAGONAL = 0.5 * np.sqrt(3.0)


def cumulative(step) -> np.ndarray:
    """Cumulative travel (M, C) from per-step travel (M - 1, C), starting at 0."""
    step = np.asarray(step, float)
    return np.concatenate([np.zeros((1,) + step.shape[1:]), np.cumsum(step, axis=0)])


def map_lower_bound(P, radius, edt, origin, res, signed: bool = False) -> np.ndarray:
    """Lower bound (M, G) on each geometry's distance to the occupied voxels, m.

    ``P`` (M, G, 3) geometry origins, ``radius`` (G,) bounding radii, ``edt``
    (nx, ny, nz) distance between voxel centres and the nearest occupied centre
    (``signed``: the signed distance field instead, read as ``max(sdf, 0) + res/2``,
    which is that distance for free voxels and at most it for a truncated field).
    Rigorous: the occupied cubes lie within ``√3/2 res`` of their centres, and the
    distance to them is 1-Lipschitz, so from the (clamped) voxel centre ``c`` of
    an origin ``p``: ``d(p) >= edt(c) - √3/2 res - |p - c|``.
    """
    n = np.array(edt.shape)
    idx = np.clip(np.floor((P - origin) / res).astype(np.int64), 0, n - 1)
    c = origin + (idx + 0.5) * res
    e = edt[idx[..., 0], idx[..., 1], idx[..., 2]]
    if signed:
        e = np.maximum(e, 0.0) + 0.5 * res
    return e - _HALF_DIAGONAL * res - np.linalg.norm(P - c, axis=-1) - radius


def origin_occupied(P, mask, origin, res) -> np.ndarray:
    """Bool (M, G): the geometry origin lies in an occupied voxel of ``mask``."""
    idx = np.floor((P - origin) / res).astype(np.int64)
    inside = np.all((idx >= 0) & (idx < np.array(mask.shape)), axis=-1)
    out = np.zeros(P.shape[:-1], bool)
    out[inside] = mask[tuple(idx[inside].T)]
    return out


def truth_lower_bound(P, radius, centres, radii) -> np.ndarray:
    """Lower bounds (M, G, N) on each geometry's distance to each primitive (bounding spheres)."""
    d = np.linalg.norm(P[:, :, None, :] - centres[None, None], axis=-1)
    return d - radius[None, :, None] - radii[None, None, :]


def exact_minimum(lower, cum, exact, best: float):
    """Exact smallest distance over (sample, geometry), with as few exact queries as bounds allow.

    Parameters
    ----------
    lower : (M, G) array
        Lower bounds of the distances, m, wherever they are positive; every
        contact (distance <= 0, a penetration depth) has ``lower <= 0``.
    cum : (M, G) array
        Cumulative travel bound of each geometry, m (a distance changes between
        samples i < j by at most ``cum[j] - cum[i]``).
    exact : callable (j, k) -> float
        The exact distance of geometry k at sample j, m.
    best : float
        Cap (m): distances at or above it are not needed.

    Returns
    -------
    values : (M, G) array
        Exact distances where measured, NaN elsewhere (there the distance is
        at least the returned minimum, up to :data:`EPS`).
    best : float
        The smallest distance (capped at the input ``best``).
    """
    M, G = lower.shape
    values = np.full((M, G), np.nan)
    if M == 0:
        return values, best
    low = lower.min(axis=0)
    order = np.argsort(low)
    for k in order:  # seed: the most promising sample of each geometry
        if low[k] >= best:
            break
        j = int(np.argmin(lower[:, k]))
        values[j, k] = exact(j, int(k))
        best = min(best, values[j, k])
    for k in map(int, order):
        if low[k] >= best:
            break
        cand = np.flatnonzero(lower[:, k] < best)
        ck, col = cum[:, k], values[:, k]
        t = 0
        while t < len(cand):
            j = int(cand[t])
            d = col[j]
            if np.isnan(d):
                if lower[j, k] >= best:
                    t += 1
                    continue
                d = col[j] = exact(j, k)
                best = min(best, d)
            # skip the samples whose distance is certainly >= best
            nxt = int(np.searchsorted(ck, ck[j] + (d - best) + EPS, side="right"))
            t = int(np.searchsorted(cand, max(nxt, j + 1)))
    if best < 0:  # contact: a penetration depth is not Lipschitz-bounded; measure every contact
        for j, k in zip(*np.nonzero((lower <= 0) & np.isnan(values)), strict=True):
            values[j, k] = exact(int(j), int(k))
        best = min(best, float(np.nanmin(values)))
    return values, best


def per_sample(values, far: float) -> np.ndarray:
    """Per-sample minimum (M,) of measured (M, G) or (M,) values (NaN: not measured), <= ``far``.

    A sample with nothing measured gets ``far``: it cannot hold the channel's
    minimum, so the minimum and its sample are kept.
    """
    v = np.where(np.isnan(values), far, values)
    if v.ndim == 2:
        v = v.min(axis=1, initial=far)
    return np.minimum(v, far)
