"""Closed-form shapes of the judge (:mod:`wbmp.judge`) and the points that sample them.

Nothing here comes from the planner (no coal, no SDF, no spheres, no voxel mesh):
every shape — the robot's URDF collision geometry (boxes, capsules, spheres) and
the true primitives (boxes, cylinders, spheres) — is a closed-form signed
distance function of points in its own frame (Quílez's box, capsule and
cylinder formulas). The sampled clearance of a robot geometry is the smallest
signed distance of its *probe points* to the obstacle, minus an offset:

* a sphere is its centre, minus its radius (exact);
* a capsule is points along its segment every :data:`SEGMENT_STEP`, minus the
  radius (within half a step of exact);
* a box is points on its surface every :data:`SURFACE_STEP` (faces, edges, corners).

Sampling can only over-estimate a clearance, by at most the points' covering
radius; :mod:`wbmp.judge.exact` decides the poses where that matters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: spacing of points on a robot box's surface, m
SURFACE_STEP = 0.02
#: spacing of points along a capsule's segment, m
SEGMENT_STEP = 0.005


@dataclass(frozen=True)
class Shape:
    """A convex shape in its local frame.

    Attributes
    ----------
    kind : str
        ``"box"`` (``size`` = half extents (3,)), ``"capsule"`` (``size`` = (radius,
        half length), axis local z), ``"sphere"`` (``size`` = (radius,)), ``"cylinder"``
        (``size`` = (radius, half height), axis local z).
    size : ndarray
    """

    kind: str
    size: np.ndarray

    def sdf(self, p) -> np.ndarray:
        """Signed distance (...,) of local points p (..., 3), m (negative inside)."""
        p = np.asarray(p, float)
        k, s = self.kind, self.size
        if k == "box":
            return _box_sdf(p, s)
        if k == "sphere":
            return np.linalg.norm(p, axis=-1) - s[0]
        if k == "capsule":
            z = np.clip(p[..., 2], -s[1], s[1])
            return np.sqrt(p[..., 0] ** 2 + p[..., 1] ** 2 + (p[..., 2] - z) ** 2) - s[0]
        if k == "cylinder":
            d = np.stack([np.hypot(p[..., 0], p[..., 1]) - s[0], np.abs(p[..., 2]) - s[1]], -1)
            return np.linalg.norm(np.maximum(d, 0.0), axis=-1) + np.minimum(d.max(-1), 0.0)
        raise ValueError(f"unknown shape {k!r}")

    @property
    def bounding_radius(self) -> float:
        """Radius (m) of a sphere about the local origin containing the shape."""
        s, k = self.size, self.kind
        if k == "box":
            return float(np.linalg.norm(s))
        if k == "sphere":
            return float(s[0])
        if k == "capsule":
            return float(s[0] + s[1])
        return float(np.hypot(s[0], s[1]))


def _box_sdf(p, h) -> np.ndarray:
    q = np.abs(p) - h
    return np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(-1), 0.0)


def _grid(lo, hi, step) -> np.ndarray:
    n = max(1, int(np.ceil((hi - lo) / step)))
    return np.linspace(lo, hi, n + 1)


def box_surface_points(h, step=SURFACE_STEP) -> np.ndarray:
    """Points (P, 3) on the surface of a box of half extents h (3,): a grid on every
    face including its edges and corners, spacing <= ``step``."""
    out = []
    for axis in range(3):
        b, c = [a for a in range(3) if a != axis]
        B, C = np.meshgrid(_grid(-h[b], h[b], step), _grid(-h[c], h[c], step), indexing="ij")
        for side in (-1.0, 1.0):
            P = np.zeros((B.size, 3))
            P[:, axis], P[:, b], P[:, c] = side * h[axis], B.ravel(), C.ravel()
            out.append(P)
    return np.unique(np.round(np.concatenate(out), 12), axis=0)


def segment_points(half_length, step=SEGMENT_STEP) -> np.ndarray:
    """Points (P, 3) on the local z axis from -half_length to +half_length."""
    z = _grid(-half_length, half_length, step)
    return np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=1)


def probe_points(shape: Shape) -> tuple[np.ndarray, float]:
    """(points (P, 3), offset m) standing for ``shape`` when measured against another:
    the other's signed distance at the points minus the offset."""
    k, s = shape.kind, shape.size
    if k == "sphere":
        return np.zeros((1, 3)), float(s[0])
    if k == "capsule":
        return segment_points(s[1]), float(s[0])
    if k == "box":
        return box_surface_points(s), 0.0
    raise ValueError(f"no probe points for {k!r}")


def primitive_shape(prim) -> Shape:
    """The :class:`Shape` of a ground-truth primitive (Box, Cylinder or Sphere)."""
    name = type(prim).__name__
    if name == "Box":
        return Shape("box", np.asarray(prim.size, float) / 2)
    if name == "Cylinder":
        return Shape("cylinder", np.array([prim.radius, prim.height / 2], float))
    if name == "Sphere":
        return Shape("sphere", np.array([prim.radius], float))
    raise TypeError(f"unknown primitive {name}")


def urdf_shape(geometry) -> Shape:
    """The :class:`Shape` of a URDF collision geometry (a coal Box, Capsule or Sphere,
    read by its attributes only)."""
    name = type(geometry).__name__
    if name == "Box":
        return Shape("box", np.asarray(geometry.halfSide, float).copy())
    if name == "Capsule":
        return Shape("capsule", np.array([geometry.radius, geometry.halfLength], float))
    if name == "Sphere":
        return Shape("sphere", np.array([geometry.radius], float))
    raise TypeError(f"the independent check has no formula for a {name}")
