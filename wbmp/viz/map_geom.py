"""Occupancy maps, obstacle primitives, point clouds and paths as meshcat objects.

Voxels are drawn either as one merged cube mesh (only faces between an
occupied and a non-occupied voxel, shading baked into vertex colours, so no
normals and no lighting are needed: about 300 bytes per surface voxel) or as a
point cloud with point size = voxel size (24 bytes per voxel) for large maps.
"""

from __future__ import annotations

import meshcat.geometry as g
import numpy as np

from wbmp.transforms import pose_wxyz_to_matrix
from wbmp.viz.robot_geom import Y_TO_Z, rgba_to_material

# (z fraction, RGB) stops of a blue -> cyan -> green -> yellow -> red height map
_STOPS = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
_COLOURS = np.array(
    [
        [0.19, 0.25, 0.75],
        [0.13, 0.65, 0.85],
        [0.30, 0.75, 0.35],
        [0.95, 0.80, 0.20],
        [0.85, 0.25, 0.20],
    ]
)

# face directions, the 4 corner offsets (in half-voxels, counter-clockwise seen
# from outside) and a brightness that stands in for lighting
_FACES = [
    ((1, 0, 0), [(1, -1, -1), (1, 1, -1), (1, 1, 1), (1, -1, 1)], 0.80),
    ((-1, 0, 0), [(-1, 1, -1), (-1, -1, -1), (-1, -1, 1), (-1, 1, 1)], 0.70),
    ((0, 1, 0), [(1, 1, -1), (-1, 1, -1), (-1, 1, 1), (1, 1, 1)], 0.75),
    ((0, -1, 0), [(-1, -1, -1), (1, -1, -1), (1, -1, 1), (-1, -1, 1)], 0.65),
    ((0, 0, 1), [(-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)], 1.00),
    ((0, 0, -1), [(-1, 1, -1), (1, 1, -1), (1, -1, -1), (-1, -1, -1)], 0.50),
]


def height_colours(z, z_range=None) -> np.ndarray:
    """RGB colours (N, 3) in [0, 1] for heights ``z`` (N,) m, blue low to red high."""
    z = np.asarray(z, float).reshape(-1)
    if z_range is None:
        z_range = (float(z.min()), float(z.max())) if len(z) else (0.0, 1.0)
    lo, hi = z_range
    f = np.clip((z - lo) / max(hi - lo, 1e-9), 0.0, 1.0)
    return np.column_stack([np.interp(f, _STOPS, _COLOURS[:, c]) for c in range(3)])


def exposed_faces(centres, resolution) -> np.ndarray:
    """Bool (N, 6): face d of voxel i has no occupied neighbour (order of ``_FACES``)."""
    c = np.asarray(centres, float).reshape(-1, 3)
    out = np.ones((len(c), 6), dtype=bool)
    if len(c) == 0:
        return out
    idx = np.round((c - c.min(axis=0)) / resolution).astype(np.int64) + 1
    dims = idx.max(axis=0) + 2
    lin = np.ravel_multi_index(tuple(idx.T), dims)
    lin_sorted = np.sort(lin)
    for d, (step, _, _) in enumerate(_FACES):
        nb = np.ravel_multi_index(tuple((idx + np.array(step)).T), dims)
        pos = np.searchsorted(lin_sorted, nb).clip(max=len(lin_sorted) - 1)
        out[:, d] = lin_sorted[pos] != nb
    return out


def voxel_mesh(centres, resolution, colours=None, opacity: float = 1.0) -> g.Mesh:
    """One merged mesh of axis-aligned cubes (edge ``resolution`` m) at ``centres`` (N, 3).

    Only faces exposed to non-occupied space are emitted; ``colours`` (N, 3) in
    [0, 1] default to :func:`height_colours`.
    """
    c = np.asarray(centres, float).reshape(-1, 3)
    col = height_colours(c[:, 2]) if colours is None else np.asarray(colours, float)
    exposed = exposed_faces(c, resolution)
    h = resolution / 2.0
    verts, cols, faces = [], [], []
    n = 0
    for d, (_, corners, shade) in enumerate(_FACES):
        sel = np.flatnonzero(exposed[:, d])
        if len(sel) == 0:
            continue
        offs = np.array(corners, float) * h  # (4, 3)
        v = (c[sel, None, :] + offs[None]).reshape(-1, 3)
        verts.append(v)
        cols.append(np.repeat(col[sel] * shade, 4, axis=0))
        base = n + 4 * np.arange(len(sel))[:, None]
        quad = base + np.array([[0, 1, 2], [0, 2, 3]]).reshape(1, 6)
        faces.append(quad.reshape(-1, 3))
        n += len(v)
    if not verts:
        verts, cols, faces = [np.zeros((3, 3))], [np.zeros((3, 3))], [np.array([[0, 1, 2]])]
    geom = g.TriangularMeshGeometry(
        np.concatenate(verts), np.concatenate(faces), color=np.concatenate(cols)
    )
    material = g.MeshBasicMaterial(vertexColors=True, opacity=float(opacity))
    if opacity < 1.0:  # see-through and not hiding what is behind it in the depth buffer
        material.properties["depthWrite"] = False
    return g.Mesh(geom, material)


def voxel_points(centres, resolution, colours=None, opacity: float = 1.0) -> g.Points:
    """Voxel centres (N, 3) as coloured points of size ``resolution`` m."""
    c = np.asarray(centres, np.float32).reshape(-1, 3)
    col = height_colours(c[:, 2]) if colours is None else np.asarray(colours)
    material = _PointsMaterial(size=float(resolution), opacity=float(opacity))
    return g.Points(g.PointsGeometry(c.T, col.astype(np.float32).T), material)


class _PointsMaterial(g.PointsMaterial):
    """meshcat's PointsMaterial with an opacity (transparent, no depth writes when < 1)."""

    def __init__(self, size=0.001, color=0xFFFFFF, opacity: float = 1.0):
        super().__init__(size=size, color=color)
        self.opacity = opacity

    def lower(self, object_data):
        data = super().lower(object_data)
        if self.opacity < 1.0:
            data.update(transparent=True, opacity=self.opacity, depthWrite=False)
        return data


def draw_voxels(
    vis, voxels, resolution, bounds=None, style="auto", max_cube_faces=60000,
    cut_height=None, above_opacity=0.12, path="wbmp/map",
) -> str:  # fmt: skip
    """Draw occupied voxels (N, 3) under ``path``; returns the style used (cubes / points).

    Voxels with centres above ``cut_height`` (m) go to ``path/above_cut``, drawn
    with ``above_opacity`` so that tall walls do not hide the robot from above;
    the rest to ``path/occupied``. Colours follow height over ``bounds`` (2, 3).
    """
    v = np.asarray(voxels, float).reshape(-1, 3)
    if style == "auto":
        n_faces = int(exposed_faces(v, resolution).sum())
        style = "cubes" if n_faces <= max_cube_faces else "points"
    z_range = None if bounds is None else (bounds[0][2], bounds[1][2])
    colours = height_colours(v[:, 2], z_range)
    above = np.zeros(len(v), bool) if cut_height is None else v[:, 2] > cut_height
    for name, sel, alpha in (("occupied", ~above, 1.0), ("above_cut", above, above_opacity)):
        if not sel.any() or alpha <= 0:
            continue
        if style == "cubes":
            obj = voxel_mesh(v[sel], resolution, colours[sel], opacity=alpha)
        else:
            obj = voxel_points(v[sel], resolution, colours[sel], opacity=alpha)
        vis[f"{path}/{name}"].set_object(obj)
    return style


def primitive_parts(prim) -> list[tuple[object, np.ndarray]]:
    """``(meshcat geometry, world T (4, 4))`` for a ground-truth Box / Cylinder / Sphere.

    Duck-typed on attributes: ``size`` (box edges), ``radius`` and ``height``
    (cylinder, axis local z), ``radius`` (sphere); ``T`` the world pose.
    """
    T = np.asarray(getattr(prim, "T", np.eye(4)), float)
    if getattr(prim, "size", None) is not None:
        return [(g.Box(list(np.asarray(prim.size, float).reshape(3))), T)]
    if getattr(prim, "height", None) is not None:
        return [(g.Cylinder(float(prim.height), float(prim.radius)), T @ Y_TO_Z)]
    if getattr(prim, "radius", None) is not None:
        return [(g.Sphere(float(prim.radius)), T)]
    raise TypeError(f"not a Box / Cylinder / Sphere primitive: {prim!r}")


def draw_primitives(vis, primitives, prefix="wbmp/obstacles", rgba=(0.9, 0.45, 0.1, 0.35)) -> int:
    """Draw translucent primitives under ``prefix``; returns how many were drawn."""
    material = rgba_to_material(rgba)
    count = 0
    for i, prim in enumerate(primitives or ()):
        for j, (geom, T) in enumerate(primitive_parts(prim)):
            node = vis[f"{prefix}/{type(prim).__name__.lower()}_{i}_{j}"]
            node.set_object(geom, material)
            node.set_transform(T)
            count += 1
    return count


def cloud_points(points, max_points=20000, seed=0) -> np.ndarray:
    """A seeded random subsample (<= max_points, 3) of a point cloud (N, 3)."""
    p = np.asarray(points, float).reshape(-1, 3)
    p = p[np.all(np.isfinite(p), axis=1)]
    if len(p) > max_points:
        rng = np.random.default_rng(seed)
        p = p[np.sort(rng.choice(len(p), max_points, replace=False))]
    return p


def polyline(points, color=0x202020) -> g.Line:
    """A line through ``points`` (N, 3), m."""
    p = np.asarray(points, np.float32).reshape(-1, 3)
    return g.Line(g.PointsGeometry(p.T), g.LineBasicMaterial(color=color))


def target_marker(vis, target, prefix="wbmp/target", scale=0.2) -> None:
    """A triad at ``target`` ((3,) position or (7,) pose [x y z qw qx qy qz]) plus a dot."""

    t = np.asarray(target, float).reshape(-1)
    T = np.eye(4)
    if len(t) >= 7:
        T = pose_wxyz_to_matrix(t[:7])
    T[:3, 3] = t[:3]
    vis[prefix].set_transform(T)
    vis[prefix]["triad"].set_object(g.triad(scale))
    vis[prefix]["dot"].set_object(g.Sphere(0.02), rgba_to_material((0.85, 0.1, 0.6, 1.0)))
