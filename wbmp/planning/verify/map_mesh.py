"""The occupied map as triangle meshes for coal: whole (:func:`voxel_mesh`) or in columns built
on demand (:class:`TiledMapMesh`).

The surface is the set of faces between occupied and free voxels (the grid's border
counts as free). Coplanar faces are merged into rectangles (two triangles each), so a
room's walls and table tops are a few hundred rectangles. Building coal's BVH over
them is most of the cost (about 16 ms for a sensed 9 × 5 m room, 90 ms for a 25 × 25 m
house), and a verification only ever asks for distances within ``far`` (0.5 m) of
the robot's path. :class:`TiledMapMesh` therefore cuts the map into columns of
``tile × tile`` voxels and builds a BVH of the rectangles meeting a column the first
time a query comes near it. The rectangles are the whole mesh's, so each triangle's
distance is the one coal computes on the whole mesh, and the smallest over the columns
within reach, capped at ``far``, is the whole mesh's distance. A penetration (a
negative distance, which for a triangle soup depends on which triangles are met) is
measured on the whole mesh instead, so that it too is the whole mesh's value.
"""

from __future__ import annotations

import coal
import numpy as np

#: columns of the tiled mesh: voxels per side in x and y (1.6 m at 5 cm)
TILE = 32
#: maps of at most this many columns are measured on the whole mesh: one BVH query is
#: cheaper than several column queries per sphere, and building it costs a room little
#: (problems/bench rooms, 4 x 4 to 8 x 8 m: 12-30 columns; the house: 256)
WHOLE_MAX_TILES = 36


def merged_rectangles(a, b, c):
    """Rectangles covering face cells (a, b, c) sorted lexicographically: (a, b0, b1, c0, c1).

    Runs along c first, then runs with equal (a, c0, c1) on consecutive b are merged
    (a two-pass greedy meshing: walls and table tops become a few rectangles). Ends
    are exclusive.
    """
    run = np.ones(len(a), bool)  # a run along c starts here
    run[1:] = (a[1:] != a[:-1]) | (b[1:] != b[:-1]) | (c[1:] != c[:-1] + 1)
    first = np.flatnonzero(run)
    last = np.r_[first[1:], len(a)] - 1
    a, b, c0, c1 = a[first], b[first], c[first], c[last] + 1
    order = np.lexsort((b, c1, c0, a))
    a, b, c0, c1 = a[order], b[order], c0[order], c1[order]
    new = np.ones(len(a), bool)
    new[1:] = (a[1:] != a[:-1]) | (c0[1:] != c0[:-1]) | (c1[1:] != c1[:-1]) | (b[1:] != b[:-1] + 1)
    start = np.flatnonzero(new)
    end = np.r_[start[1:], len(a)] - 1
    return a[start], b[start], b[end] + 1, c0[start], c1[start]


def face_quads(mask) -> np.ndarray:
    """Corners (N, 4, 3) in voxel-index units of the merged faces of ``mask`` (nx, ny, nz).

    Per axis, one difference of the mask along it gives both sides' faces (+1: free to
    occupied, -1: occupied to free); only the face cells are handled after that.
    """
    quads = []
    for axis in range(3):
        b_ax, c_ax = [ax for ax in range(3) if ax != axis]
        P = np.zeros((mask.shape[axis] + 2, mask.shape[b_ax], mask.shape[c_ax]), np.int8)
        P[1:-1] = np.transpose(mask, (axis, b_ax, c_ax))
        d = np.diff(P, axis=0)  # d[i] on the plane between voxels i - 1 and i
        faces = np.flatnonzero(d)  # one scan for both sides, in (plane, b, c) order
        sign = d.ravel()[faces]
        for side, value in ((-1, 1), (1, -1)):
            pl, B, C = np.unravel_index(faces[sign == value], d.shape)
            if not len(pl):
                continue
            A = pl if side < 0 else pl - 1  # the occupied voxel owning the face
            A, B0, B1, C0, C1 = merged_rectangles(A, B, C)
            quad = np.zeros((len(A), 4, 3), np.int64)
            quad[:, :, axis] = (A + (1 if side > 0 else 0))[:, None]
            quad[:, :, b_ax] = np.stack([B0, B1, B1, B0], axis=1)
            quad[:, :, c_ax] = np.stack([C0, C0, C1, C1], axis=1)
            quads.append(quad)
    return np.concatenate(quads) if quads else np.zeros((0, 4, 3), np.int64)


def quads_bvh(quads, origin, resolution) -> coal.BVHModelOBBRSS | None:
    """coal BVH of rectangles (N, 4, 3) in voxel-index units (two triangles each); None if empty."""
    if not len(quads):
        return None
    V = (quads * resolution + np.asarray(origin, float)).reshape(-1, 3)
    k = 4 * np.arange(len(V) // 4)[:, None]
    T = np.concatenate([k + [0, 1, 2], k + [0, 2, 3]])
    m = coal.BVHModelOBBRSS()
    m.beginModel(len(T), len(V))
    m.addVertices(V.astype(float))
    m.addTriangles(T.astype(np.int64))
    m.endModel()
    return m


def voxel_mesh(mask, origin, resolution) -> coal.BVHModelOBBRSS | None:
    """Triangle mesh (BVH) of the faces between occupied and free voxels of ``mask`` (the
    whole map at once; None when nothing is occupied)."""
    mask = np.asarray(mask, bool)
    if not mask.any():
        return None
    return quads_bvh(face_quads(mask), origin, resolution)


class TiledMapMesh:
    """The faces of ``mask`` in columns of ``tile × tile`` voxels, each column's BVH built on
    first use (see the module docstring).

    Parameters
    ----------
    mask : bool ndarray (nx, ny, nz)
        Occupied voxels.
    origin : (3,) array, m
    resolution : float, m
    tile : int
        Voxels per column side in x and y.
    whole_max_tiles : int
        Maps of at most this many columns are measured on the whole mesh
        (:data:`WHOLE_MAX_TILES`; 0: always by columns).
    """

    def __init__(self, mask, origin, resolution, tile: int = TILE, whole_max_tiles=None):
        self.mask = np.asarray(mask, bool)
        self.origin = np.asarray(origin, float).reshape(3)
        self.res = float(resolution)
        self.tile = int(tile)
        nx, ny = self.mask.shape[:2]
        self.n_tiles = (-(-nx // self.tile), -(-ny // self.tile))
        cap = WHOLE_MAX_TILES if whole_max_tiles is None else int(whole_max_tiles)
        self.by_columns = self.n_tiles[0] * self.n_tiles[1] > cap
        self.empty = not self.mask.any()
        self._quads = None  # (N, 4, 3) the whole mesh's rectangles, made on first use
        self._span = None  # (N, 4): the columns each rectangle meets, i0, j0, i1, j1 (closed)
        self._columns: dict = {}
        self._whole = None

    def built(self) -> int:
        """Number of columns meshed so far."""
        return len(self._columns)

    def quads(self) -> np.ndarray:
        """The whole mesh's rectangles (N, 4, 3), voxel-index units (:func:`face_quads`)."""
        if self._quads is None:
            self._quads = face_quads(self.mask)
            xy = self._quads[:, :, :2]
            lo, hi = xy.min(axis=1) // self.tile, xy.max(axis=1) // self.tile
            top = np.array(self.n_tiles) - 1
            self._span = np.concatenate([np.minimum(lo, top), np.minimum(hi, top)], axis=1)
        return self._quads

    def prepare(self) -> None:
        """Build now what the first queries would build: the whole mesh when the map is
        measured whole (a room); nothing for a map measured by columns (a house), whose
        columns are meshed where a query comes near."""
        if not self.by_columns:
            self.whole()

    def whole(self) -> coal.BVHModelOBBRSS | None:
        """The whole map's mesh (:func:`voxel_mesh`'s), built once; None when empty."""
        if self._whole is None and not self.empty:
            self._whole = quads_bvh(self.quads(), self.origin, self.res)
        return self._whole

    def column(self, i: int, j: int) -> coal.BVHModelOBBRSS | None:
        """The BVH of the rectangles meeting column (i, j) (built once; None when none do)."""
        key = (i, j)
        if key not in self._columns:
            quads = self.quads()
            i0, j0, i1, j1 = self._span.T
            meet = (i0 <= i) & (i <= i1) & (j0 <= j) & (j <= j1)
            self._columns[key] = quads_bvh(quads[meet], self.origin, self.res)
        return self._columns[key]

    def distance(self, geometry, tf, radius: float, far: float, req) -> float:
        """Distance (m) from a coal ``geometry`` at ``tf`` (bounded by a ball of ``radius`` m
        round its origin) to the map surface, capped at ``far``: the whole mesh's value.

        Only the columns whose box lies within ``far + radius`` of the origin in x and y
        are measured (a nearer rectangle meets one of them); a negative distance is
        measured again on the whole mesh.
        """
        if self.empty:
            return far
        if not self.by_columns:
            res = coal.DistanceResult()
            return min(far, coal.distance(geometry, tf, self.whole(), _EYE, req, res))
        p = np.asarray(tf.getTranslation(), float)[:2]
        side = self.tile * self.res
        reach = far + radius
        top = np.array(self.n_tiles) - 1
        lo = np.clip(np.floor((p - reach - self.origin[:2]) / side).astype(int), 0, top)
        hi = np.clip(np.floor((p + reach - self.origin[:2]) / side).astype(int), 0, top)
        d = far
        for i in range(lo[0], hi[0] + 1):
            for j in range(lo[1], hi[1] + 1):
                box_lo = self.origin[:2] + np.array([i, j]) * side
                gap = np.maximum(np.maximum(box_lo - p, p - box_lo - side), 0.0)
                if np.hypot(*gap) - radius >= d:
                    continue
                mesh = self.column(i, j)
                if mesh is not None:
                    d = min(d, coal.distance(geometry, tf, mesh, _EYE, req, coal.DistanceResult()))
        if d < 0.0:  # in contact: the whole mesh's penetration value
            d = min(
                far, coal.distance(geometry, tf, self.whole(), _EYE, req, coal.DistanceResult())
            )
        return d


_EYE = coal.Transform3s()
