"""Signed Euclidean distance field on an occupancy grid.

Sign and surface convention: the obstacle surface is the boundary between
occupied and free voxels. A free voxel stores the Euclidean distance from its
centre to the nearest occupied voxel centre minus half a voxel (so a free voxel
sharing a face with an occupied one stores +res/2, the distance to that face);
an occupied voxel stores minus (distance to the nearest free voxel centre minus
half a voxel). Values are in metres, positive outside obstacles. Between voxel
centres the field is trilinear (continuous, zero on a flat boundary); outside
the centre span the numpy queries clamp the point to it (the CasADi interpolant
extrapolates linearly instead: query inside the window).

For the optimiser, :meth:`SignedDistanceField.casadi_interpolant` builds a
``casadi.interpolant(..., 'linear')`` on a cropped window only (cheap to build,
~0.07 s for a full 768 k-voxel grid per LIBRARY_FACTS); the numpy queries are the
same trilinear formula, so both agree to round-off.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from wbmp.errors import InputError
from wbmp.perception.column_sdf import column_signed_distance
from wbmp.perception.truncated_edt import truncated_sq_edt

try:  # exact squared EDT in C++; optional: scipy's EDT gives the same values without it
    import edt as _edt_lib
except ImportError:  # pragma: no cover
    _edt_lib = None


#: squared voxel distances below this are whole numbers exact in float32 (``edt``'s output)
_F32_EXACT = 2**24


def voxel_edt(mask) -> np.ndarray:
    """Euclidean distance (voxels) of each True voxel to the nearest False one.

    With the ``edt`` package (exact squared EDT of Felzenszwalb & Huttenlocher, one
    thread): the square root, in float64, of its whole-number squared distances, which
    are exact in its float32 output while ``nx² + ny² + nz² < 2**24``. That is bit for
    bit scipy's result (the square root of the same whole numbers, tested), at a third
    less time on a sensed room's grid and a quarter of it on a mostly occupied one.
    Otherwise scipy's EDT, which runs ~1.6x faster with the smallest axis first in
    memory, so the array is transposed to ascending axis sizes and back.
    """
    if _edt_lib is not None and sum(int(n) ** 2 for n in mask.shape) < _F32_EXACT:
        sq = _edt_lib.edtsq(np.ascontiguousarray(mask, bool), parallel=1)
        return np.sqrt(sq, dtype=np.float64)
    return scipy_edt(mask)


def scipy_edt(mask) -> np.ndarray:
    """:func:`voxel_edt` by ``scipy.ndimage.distance_transform_edt`` (the reference)."""
    perm = tuple(int(a) for a in np.argsort(mask.shape, kind="stable"))
    inv = tuple(int(a) for a in np.argsort(perm))
    d = ndimage.distance_transform_edt(np.ascontiguousarray(np.transpose(mask, perm)))
    return np.transpose(d, inv)


#: reaches (voxels) of the truncated inside transforms tried in turn; deeper: the full one
INSIDE_REACH = (3, 11)
#: occupied share of the obstacles' box up to which the truncated transforms are tried
SHELL_FRACTION = 0.5


def _inside_edt(mask) -> tuple[tuple, np.ndarray]:
    """Distance (voxels) of occupied voxels to the nearest free one, computed on their bounding box.

    Returns the box (a tuple of slices) and the distances in it; every voxel outside
    it is free (distance 0). Exact: with a one-voxel free margin, clamping any outside
    free voxel to the padded box gives a free voxel in the margin that is no farther.
    Sensed obstacles are shells a few voxels thick, so a box whose voxels are mostly
    free first goes through the squared EDT truncated at 3, then 11 voxels
    (:data:`INSIDE_REACH`; :mod:`wbmp.perception.truncated_edt`, exact up to there,
    small-integer passes); only when some occupied voxel lies deeper still does the full
    3-D transform of the box run. A box mostly occupied (``unknown: occupied`` counts
    the unseen space) goes to it at once: it holds deep voxels. Both give ``sqrt`` of the
    same integer squared distances, bit for bit.
    """
    lo, hi = _bbox(mask)
    lo = np.maximum(lo - 1, 0)
    hi = np.minimum(hi + 1, mask.shape)
    sl = tuple(slice(a, b) for a, b in zip(lo, hi, strict=True))
    sub = mask[sl]
    if np.count_nonzero(sub) <= sub.size * SHELL_FRACTION:
        free = ~mask
        for r in INSIDE_REACH:
            d2 = truncated_sq_edt(free, lo, hi, r)
            if not (d2[sub] > r * r).any():
                return sl, np.sqrt(d2.astype(np.float64))
    return sl, voxel_edt(sub)  # a thick obstacle: the full transform


def _bbox(mask):
    """Index bounds ``lo`` (3,), ``hi`` (3,) (exclusive) of the True voxels of a non-empty mask."""
    lo, hi = np.zeros(3, int), np.zeros(3, int)
    for a in range(3):
        hit = np.flatnonzero(mask.any(axis=tuple(b for b in range(3) if b != a)))
        lo[a], hi[a] = hit[0], hit[-1] + 1
    return lo, hi


class SignedDistanceField:
    """Signed distances (m) sampled at voxel centres ``origin + (idx + 0.5) * resolution``.

    Parameters
    ----------
    values : (nx, ny, nz) array, m
    origin : (3,) array, m (min corner of the voxel grid)
    resolution : float, m
    """

    def __init__(self, values, origin, resolution):
        v = np.asarray(values, dtype=float)
        if v.ndim != 3:
            raise InputError(f"SDF values must be 3-D, got shape {v.shape}")
        for a in range(3):  # trilinear needs two samples per axis
            if v.shape[a] == 1:
                v = np.concatenate([v, v], axis=a)
        self.values = v
        self.origin = np.asarray(origin, float).reshape(3)
        self.resolution = float(resolution)
        self.shape = v.shape

    @classmethod
    def from_occupancy(cls, mask, origin, resolution) -> SignedDistanceField:
        """SDF of a bool occupancy mask (nx, ny, nz) (True = obstacle).

        Masks whose columns take few distinct z-profiles (extruded 2-D maps, upright
        boxes) go through :func:`wbmp.perception.column_sdf.column_signed_distance`
        (exact, 2-D transforms only); others through a 3-D EDT.
        """
        mask = np.asarray(mask, bool)
        res = float(resolution)
        big = float(np.linalg.norm(np.array(mask.shape) * res))
        if not mask.any():
            return cls(np.full(mask.shape, big), origin, res)
        if mask.all():
            return cls(np.full(mask.shape, -big), origin, res)

        vals = column_signed_distance(mask, res)  # extruded maps: 2-D transforms only
        if vals is not None:
            return cls(vals, origin, res)
        vals = voxel_edt(~mask)
        sl, inside = _inside_edt(mask)
        vals[sl] -= inside  # outside the box: minus 0
        vals *= res
        np.add(vals, 0.5 * res, out=vals, where=mask)  # vals - (-res / 2), in place
        np.subtract(vals, 0.5 * res, out=vals, where=~mask)
        return cls(vals, origin, res)

    # ------------------------------------------------------------ geometry
    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) min and max voxel-grid corner, m."""
        return np.stack([self.origin, self.origin + np.array(self.shape) * self.resolution])

    def axis_centres(self, axis: int) -> np.ndarray:
        """Sample coordinates (n,) along ``axis``, m."""
        return self.origin[axis] + (np.arange(self.shape[axis]) + 0.5) * self.resolution

    # ------------------------------------------------------------ queries
    def _cell(self, points):
        p = np.asarray(points, float).reshape(-1, 3)
        n = np.array(self.shape)
        f = (p - self.origin) / self.resolution - 0.5
        fc = np.clip(f, 0.0, n - 1.0)
        i0 = np.minimum(np.floor(fc).astype(np.int64), n - 2)
        return i0, fc - i0, (f >= 0) & (f <= n - 1)

    def query_with_gradient(self, points):
        """Trilinear value (N,) m and gradient (N, 3) (m/m) at points (N, 3) m.

        The gradient is the exact derivative of the trilinear interpolant (zero
        along axes where the point lies outside the sample span and is clamped).
        """
        i0, t, inside = self._cell(points)
        c000, c100, c010, c110, c001, c101, c011, c111 = self._corners(i0)
        tx, ty, tz = t.T
        ux, uy, uz = 1 - tx, 1 - ty, 1 - tz
        c00 = c000 * ux + c100 * tx
        c10 = c010 * ux + c110 * tx
        c01 = c001 * ux + c101 * tx
        c11 = c011 * ux + c111 * tx
        c0 = c00 * uy + c10 * ty
        c1 = c01 * uy + c11 * ty
        val = c0 * uz + c1 * tz
        dx0 = (c100 - c000) * uy + (c110 - c010) * ty
        dx1 = (c101 - c001) * uy + (c111 - c011) * ty
        gx = dx0 * uz + dx1 * tz
        gy = (c10 - c00) * uz + (c11 - c01) * tz
        gz = c1 - c0
        grad = np.stack([gx, gy, gz], axis=1) / self.resolution
        return val, np.where(inside, grad, 0.0)

    def _corners(self, i0) -> tuple:
        """The eight samples (N,) each of the cells whose lower corners are ``i0`` (N, 3),
        in the order (0,0,0), (1,0,0), (0,1,0), (1,1,0), (0,0,1), (1,0,1), (0,1,1), (1,1,1);
        read from the flat samples (a view: a field updated in place stays current)."""
        v = self.values
        ix, iy, iz = i0.T
        if not v.flags.c_contiguous:
            return tuple(v[ix + a, iy + b, iz + d] for d in (0, 1) for b in (0, 1) for a in (0, 1))
        _, ny, nz = v.shape
        flat = v.ravel()
        base = (ix * ny + iy) * nz + iz
        sx, sy = ny * nz, nz
        return tuple(
            flat[base + (a * sx + b * sy + d)] for d in (0, 1) for b in (0, 1) for a in (0, 1)
        )

    def query(self, points) -> np.ndarray:
        """Trilinear value (N,) m at points (N, 3) m."""
        return self.query_with_gradient(points)[0]

    def voxel_values(self, points) -> np.ndarray:
        """Value of the voxel containing each point (N, 3) (nearest sample, no interpolation)."""
        p = np.asarray(points, float).reshape(-1, 3)
        idx = np.floor((p - self.origin) / self.resolution).astype(np.int64)
        idx = np.clip(idx, 0, np.array(self.shape) - 1)
        return self.values[idx[:, 0], idx[:, 1], idx[:, 2]]

    # ------------------------------------------------------------ windows
    def crop(self, lo, hi, margin: float = 0.0) -> SignedDistanceField:
        """Sub-field whose sample span covers the box [lo - margin, hi + margin] (clipped)."""
        lo = np.asarray(lo, float).reshape(3) - margin
        hi = np.asarray(hi, float).reshape(3) + margin
        n = np.array(self.shape)
        i0 = np.clip(np.floor((lo - self.origin) / self.resolution - 0.5).astype(int), 0, n - 2)
        i1 = np.clip(np.ceil((hi - self.origin) / self.resolution - 0.5).astype(int) + 1, i0 + 2, n)
        sub = self.values[i0[0] : i1[0], i0[1] : i1[1], i0[2] : i1[2]]
        return SignedDistanceField(sub.copy(), self.origin + i0 * self.resolution, self.resolution)

    def casadi_interpolant(self, lo=None, hi=None, margin: float = 0.0, name: str = "sdf"):
        """CasADi ``interpolant('linear')`` of the field on the window [lo, hi] (all if None).

        Returns
        -------
        casadi.Function
            ``x (3) -> sdf (1)``; values are trilinear on the same samples as
            :meth:`query`. Cropping keeps the build cost and the table small.
        """
        # lazy: CasADi is heavy; loaded on first use
        import casadi as ca

        f = (
            self
            if lo is None and hi is None
            else self.crop(
                self.bounds[0] if lo is None else lo, self.bounds[1] if hi is None else hi, margin
            )
        )
        grid = [f.axis_centres(a) for a in range(3)]
        opts = {"lookup_mode": ["exact"] * 3}
        return ca.interpolant(name, "linear", grid, f.values.ravel(order="F"), opts)

    def save(self, path) -> None:
        """Save to ``.npz`` (values, origin, resolution)."""
        np.savez_compressed(
            path, values=self.values, origin=self.origin, resolution=self.resolution
        )

    @classmethod
    def load(cls, path) -> SignedDistanceField:
        """Load from :meth:`save` output."""
        with np.load(path) as f:
            return cls(f["values"], f["origin"], float(f["resolution"]))
