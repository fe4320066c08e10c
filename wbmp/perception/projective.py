"""Projective fusion of one depth frame into a log-odds grid: hits, misses and shadow in one pass.

Rules (those of :meth:`OccupancyGrid.integrate_depth`, plus the shadow):

* **hit**: the voxel holding the back-projected return of each valid pixel whose world
  ``z >= floor_height`` (every pixel: every 2nd in u and v loses 11-14 % of the hit
  voxels of a run's frames, at grazing angles);
* **miss**: a voxel of the camera frustum whose centre projects onto a pixel with a
  return (or a beyond-range reading, cleared up to ``max_range``) and lies at least
  one voxel nearer along the optical axis than the measured depth;
* **shadow** (optional): a voxel not missed by this frame that meets the frame's
  shadow volume, the space up to ``shadow`` m behind each return above the floor
  along its ray (:mod:`wbmp.perception.shadow`: centre or a corner inside); its
  log-odds is raised to ``l_occ + 0.01`` (one miss frees it again), before the hits.

Hits win over misses. Each frustum voxel is projected once (its centre's pixel), as
in KinectFusion [1] and voxblox's projective TSDF integrator [2]; the frustum is the
camera's pyramid up to the largest depth (+ ``shadow``) cut to the grid, enumerated
slab by slab along the grid axis nearest the optical axis, each slab only over the
bounding box of the pyramid's section. Returns are binned into voxels from the
organised image with 1-D ray tables (no per-pixel matrix product). The geometry is
float32; the log-odds equal the float64 ray casting of ``OccupancyGrid.integrate_depth``
except at a few voxels per frame where rounding moves a centre across a pixel border
(<= 1e-4 of the voxels, tested). Against the earlier ray-marched shadow (every 2nd
pixel, half-voxel steps along each ray, the voxel of every step marked) the states
agree on 99 % of the touched voxels of a rendered box scene (tested: >= 98.5 %).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from wbmp.perception.shadow import ShadowVolume

#: log-odds above the occupancy threshold given to shadow voxels
SHADOW_MARGIN = 0.01


@dataclass(frozen=True)
class FrameVoxels:
    """Flat voxel indices one frame touches (each sorted, unique; ``miss`` disjoint from both)."""

    hit: np.ndarray
    miss: np.ndarray
    shadow: np.ndarray

    @property
    def touched(self) -> np.ndarray:
        """All touched flat indices, each once."""
        return np.concatenate([self.hit, self.miss, self.shadow[~_member(self.shadow, self.hit)]])


@lru_cache(maxsize=8)
def _pixel_tables(intr):
    """Normalised image coordinates ``xu`` (W,), ``yv`` (H,) and ray length at z = 1 (H, W)."""
    xu = (np.arange(intr.width) - intr.cx) / intr.fx
    yv = (np.arange(intr.height) - intr.cy) / intr.fy
    norm = np.sqrt(1.0 + xu[None, :] ** 2 + yv[:, None] ** 2).astype(np.float32)
    return xu, yv, norm


def pixel_voxels(grid, d, valid, intr, T, floor_height):
    """Voxel of each pixel's return, and which returns lie above the floor.

    The world point of pixel (u, v) at depth ``Z`` is ``t + Z (R [xu, yv, 1])``; per
    world axis the ray is a column table plus a row table, so each voxel coordinate
    is ``(t_c - o_c) / res + Z (col_c[u] + row_c[v])`` (float32).

    Parameters
    ----------
    grid : OccupancyGrid
    d : float32 ndarray (H, W), m
    valid : bool ndarray (H, W)
    intr : KinectIntrinsics
    T : ndarray (4, 4), optical frame in world
    floor_height : float or None, m

    Returns
    -------
    flat : int32 ndarray (H, W)
        Flat voxel index (meaningless where not ``hit``).
    hit : bool ndarray (H, W)
        Valid, above the floor and inside the grid.
    above : bool ndarray (H, W)
        Valid and above the floor (may leave the grid).
    """
    R, t = T[:3, :3], T[:3, 3]
    xu, yv, _ = _pixel_tables(intr)
    res = grid.resolution
    n = grid.shape
    above = valid.copy()
    hit = valid.copy()
    flat = np.zeros(d.shape, np.int32)
    for c in range(3):
        col = ((R[c, 0] * xu + R[c, 2]) / res).astype(np.float32)
        row = (R[c, 1] * yv / res).astype(np.float32)
        f = row[:, None] + col[None, :]
        f *= d
        f += np.float32((t[c] - grid.origin[c]) / res)
        if c == 2 and floor_height is not None:
            above &= f >= np.float32((floor_height - grid.origin[2]) / res)
        fi = np.floor(f, out=f).astype(np.int32)
        hit &= fi.view(np.uint32) < n[c]  # 0 <= fi < n
        flat *= n[c]
        flat += fi
    hit &= above
    return flat, hit, above


def _unique_flat(flat, size) -> np.ndarray:
    """Sorted unique values of the int array ``flat`` in ``[0, size)`` (a bool scratch, no sort)."""
    seen = np.zeros(size, bool)
    seen[flat] = True
    return np.flatnonzero(seen)


def _slab_axis(R) -> int:
    """Grid axis most parallel to the optical axis (world direction ``R[:, 2]``)."""
    return int(np.argmax(np.abs(R[:, 2])))


def _pyramid_corners(intr, R, t, zmax):
    """World corners (5, 3) of the camera pyramid up to depth ``zmax`` (apex last)."""
    uv = [
        (u, v)
        for u in (-intr.cx / intr.fx, (intr.width - intr.cx) / intr.fx)
        for v in (-intr.cy / intr.fy, (intr.height - intr.cy) / intr.fy)
    ]
    far = np.array([[u * zmax, v * zmax, zmax] for u, v in uv])
    return np.vstack([far @ R.T + t, t])


@lru_cache(maxsize=4)
def _edge_pairs(n: int):
    """Index arrays (i, j) of every pair i < j of ``n`` points (the hull's candidate edges)."""
    i, j = np.triu_indices(n, k=1)
    return i, j


def _section_box(corners, axis, a0, a1):
    """Bounding box (2, 3) of the pyramid (hull of ``corners``) within ``a0 <= x[axis] <= a1``.

    The section of a convex hull by a slab is the hull of its vertices inside the slab
    and the crossings of its edges with the slab's planes.
    """
    pts = [corners[(corners[:, axis] >= a0) & (corners[:, axis] <= a1)]]
    i, j = _edge_pairs(len(corners))
    p, q = corners[i], corners[j]
    dq = q[:, axis] - p[:, axis]
    ok = np.abs(dq) >= 1e-12
    p, q, dq = p[ok], q[ok], dq[ok]
    for plane in (a0, a1):  # every edge crossing the plane: p + s (q - p), 0 <= s <= 1
        s = (plane - p[:, axis]) / dq
        m = (s >= 0.0) & (s <= 1.0)
        pts.append(p[m] + s[m, None] * (q[m] - p[m]))
    pts = np.vstack(pts)
    if not len(pts):
        return None
    return np.stack([pts.min(0), pts.max(0)])


def frustum_voxels(grid, d, near_lim, intr, T, shadow=None, slab: int = 8):
    """Miss and shadow voxels of one frame by projecting the frustum voxels' centres.

    Parameters
    ----------
    grid : OccupancyGrid
    d : float32 ndarray (H, W)
        Depth used for misses (0: pixel ignored; beyond-range readings set to
        ``max_range + res`` clear up to ``max_range``).
    near_lim : float32 ndarray (H, W)
        ``d - res``: a voxel centre with optical depth below it is a miss.
    intr : KinectIntrinsics
    T : ndarray (4, 4)
    shadow : ShadowVolume, optional
        Voxels meeting it (and not missed) are shadow.
    slab : int
        Slab thickness (voxels) along the axis nearest the optical axis.

    Returns
    -------
    miss, shadow : ndarray int64, sorted flat indices
    """
    res = grid.resolution
    R, t = T[:3, :3], T[:3, 3]
    zmax = float(d.max())
    if shadow is not None:
        zmax = max(zmax, shadow.z_max + shadow.half_diag)
    corners = _pyramid_corners(intr, R, t, zmax)
    n = np.array(grid.shape)
    axis = _slab_axis(R)
    lo_all = np.clip(np.floor((corners.min(0) - grid.origin) / res).astype(int), 0, n)
    hi_all = np.clip(np.ceil((corners.max(0) - grid.origin) / res).astype(int) + 1, 0, n)
    miss, shad = [], []
    for s0 in range(lo_all[axis], hi_all[axis], slab):
        s1 = min(s0 + slab, hi_all[axis])
        a0 = grid.origin[axis] + s0 * res
        box = _section_box(corners, axis, a0, a0 + (s1 - s0) * res)
        if box is None:
            continue
        lo = np.clip(np.floor((box[0] - grid.origin) / res).astype(int) - 1, lo_all, hi_all)
        hi = np.clip(np.ceil((box[1] - grid.origin) / res).astype(int) + 1, lo_all, hi_all)
        lo[axis], hi[axis] = s0, s1
        if np.any(hi <= lo):
            continue
        m, s = _project_box(grid, near_lim, shadow, intr, R, t, lo, hi)
        miss.append(m)
        if s is not None:
            shad.append(s)

    def cat(parts):
        return np.sort(np.concatenate(parts)).astype(np.int64) if parts else np.zeros(0, np.int64)

    if shad:  # shadow candidates of all slabs: flat index, optical-frame centre
        flat, x, y, z = (np.concatenate(a) for a in zip(*shad, strict=True))
        shad = [flat[shadow.voxels_in(x, y, z, R, res)]]
    return cat(miss), cat(shad)


def _project_box(grid, near_lim, shadow, intr, R, t, lo, hi):
    """Miss flat indices among the voxels of the index box ``[lo, hi)`` and the shadow
    candidates (flat index, optical-frame centre x, y, z) or None."""
    res = grid.resolution
    n = grid.shape
    # camera-frame coordinates of the voxel centres as a sum of three 1-D terms (float32)
    a0 = R.T @ (grid.origin + (lo + 0.5) * res - t)
    ii = [np.arange(hi[a] - lo[a]) for a in range(3)]
    x, y, z = (
        (a0[c] + ii[0] * (R[0, c] * res)).astype(np.float32)[:, None, None]
        + (ii[1] * (R[1, c] * res)).astype(np.float32)[None, :, None]
        + (ii[2] * (R[2, c] * res)).astype(np.float32)[None, None, :]
        for c in range(3)
    )
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        inv = np.float32(1.0) / z
        ok = z > np.float32(1e-6)
        u = x * inv
        u *= np.float32(intr.fx)
        u += np.float32(intr.cx)
        np.rint(u, out=u)
        v = y * inv
        v *= np.float32(intr.fy)
        v += np.float32(intr.cy)
        np.rint(v, out=v)
        ok &= (u >= 0) & (u < intr.width) & (v >= 0) & (v < intr.height)
    ui = np.where(ok, u, 0).astype(np.int32)
    vi = np.where(ok, v, 0).astype(np.int32)
    pix = vi * np.int32(intr.width)
    pix += ui
    flat = (
        ((lo[0] + ii[0]) * (n[1] * n[2])).astype(np.int32)[:, None, None]
        + ((lo[1] + ii[1]) * n[2]).astype(np.int32)[None, :, None]
        + (lo[2] + ii[2]).astype(np.int32)[None, None, :]
    )
    miss = ok & (z < near_lim.reshape(-1)[pix])
    out_s = None
    if shadow is not None:
        rest = np.flatnonzero(ok & ~miss)
        zr = z.reshape(-1)[rest]
        keep = shadow.candidates(shadow.block_index(ui.reshape(-1)[rest], vi.reshape(-1)[rest]), zr)
        cand = rest[keep]
        out_s = (flat.reshape(-1)[cand], x.reshape(-1)[cand], y.reshape(-1)[cand], zr[keep])
    return flat[miss], out_s


@dataclass(frozen=True)
class FramePixels:
    """One depth frame's pixels binned into the grid (:func:`frame_pixels`).

    Attributes
    ----------
    d : float32 ndarray (H, W)
        Depth, m, 0 where there is no valid return.
    valid, far : bool ndarray (H, W)
        Valid returns; beyond-range readings.
    flat, hit, above : ndarray (H, W)
        :func:`pixel_voxels` of the valid returns.
    """

    d: np.ndarray
    valid: np.ndarray
    far: np.ndarray
    flat: np.ndarray
    hit: np.ndarray
    above: np.ndarray


def frame_pixels(grid, depth, intr, T, floor_height=None) -> FramePixels:
    """The valid returns of ``depth`` (H, W) m and their voxels (:func:`pixel_voxels`),
    computed once for :func:`frame_voxels` and
    :func:`wbmp.perception.sensor_model.new_surface` of the same frame."""
    d = np.asarray(depth, np.float32)
    with np.errstate(invalid="ignore"):
        valid = (d >= np.float32(intr.min_range)) & (d <= np.float32(intr.max_range))
        far = (d > np.float32(intr.max_range)) & np.isfinite(d)
    d = np.where(valid, d, np.float32(0))
    flat, hit, above = pixel_voxels(grid, d, valid, intr, np.asarray(T, float), floor_height)
    return FramePixels(d, valid, far, flat, hit, above)


def frame_voxels(
    grid, depth, intr, T, floor_height=None, shadow=0.0, source=None, pixels=None
) -> FrameVoxels:
    """Voxels one depth frame hits, misses and shadows (rules in the module docstring).

    Parameters
    ----------
    grid : OccupancyGrid
    depth : ndarray (H, W), m; 0 / NaN / below ``min_range``: no return
    intr : KinectIntrinsics
    T : ndarray (4, 4), optical frame in world
    floor_height : float, optional
        Returns below it are not hits and cast no shadow; voxels below it get none.
    shadow : float
        Shadow depth behind returns along the ray, m (0: none).
    source : bool ndarray (H, W), optional
        Pixels whose return may cast a shadow (default: every return above the floor;
        :func:`wbmp.perception.sensor_model.new_surface`: new surfaces only).
    pixels : FramePixels, optional
        :func:`frame_pixels` of this frame, when already computed.

    Returns
    -------
    FrameVoxels
    """
    T = np.asarray(T, float)
    res = grid.resolution
    px = pixels if pixels is not None else frame_pixels(grid, depth, intr, T, floor_height)
    valid, far, flat, hit, above = px.valid, px.far, px.flat, px.hit, px.above
    d = px.d.copy()  # beyond-range readings are set below
    size = int(np.prod(grid.shape))
    hits = _unique_flat(flat[hit], size)
    d[far] = np.float32(intr.max_range + res)
    empty = np.zeros(0, np.int64)
    if not (valid | far).any():
        return FrameVoxels(hits, empty, empty)
    near_lim = np.where(d > 0, d - np.float32(res), np.float32(0))
    vol = None
    if shadow > 0:
        norm = _pixel_tables(intr)[2]
        src = above if source is None else above & np.asarray(source, bool)
        vol = ShadowVolume.from_frame(d, src, norm, intr, shadow, res)
    miss, shad = frustum_voxels(grid, d, near_lim, intr, T, vol)
    if floor_height is not None and len(shad):
        k = shad % grid.shape[2]
        shad = shad[grid.origin[2] + (k + 0.5) * res >= floor_height]
    miss = miss[~_member(miss, hits)]
    return FrameVoxels(hits, miss, shad)


def _member(a, b_sorted) -> np.ndarray:
    """Bool (len(a),): ``a[i]`` in the sorted array ``b_sorted``."""
    if not len(b_sorted) or not len(a):
        return np.zeros(len(a), bool)
    i = np.minimum(np.searchsorted(b_sorted, a), len(b_sorted) - 1)
    return b_sorted[i] == a


def apply_frame(grid, fv: FrameVoxels) -> None:
    """Update ``grid.logodds`` with one frame's voxels: shadow, then misses, then hits; clamp."""
    lo = grid.logodds.reshape(-1)
    if len(fv.shadow):
        lo[fv.shadow] = np.maximum(lo[fv.shadow], np.float32(grid.l_occ + SHADOW_MARGIN))
    lo[fv.miss] += np.float32(grid.l_miss)
    lo[fv.hit] += np.float32(grid.l_hit)
    idx = fv.touched
    lo[idx] = np.clip(lo[idx], grid.l_min, grid.l_max)
