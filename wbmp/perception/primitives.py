"""Ground-truth obstacle primitives, analytic ray casting and inside tests.

Every primitive is centred on its pose ``T`` (4, 4, world): a box spans
``+-size/2`` along its axes, a cylinder has its axis along local z with
``height`` centred on the origin, a sphere is centred on the origin.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wbmp.errors import InputError
from wbmp.transforms import pose_wxyz_to_matrix


def _pose(T) -> np.ndarray:
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4):
        raise InputError(f"pose must be a (4, 4) transform, got shape {T.shape}")
    return T


@dataclass(frozen=True, eq=False)
class Box:
    """Box with edge lengths ``size`` (3,) m at pose ``T`` (4, 4)."""

    size: np.ndarray
    T: np.ndarray = field(default_factory=lambda: np.eye(4))

    def __post_init__(self):
        s = np.asarray(self.size, float).reshape(3)
        if np.any(s <= 0):
            raise InputError(f"box size must be positive, got {s.tolist()}")
        object.__setattr__(self, "size", s)
        object.__setattr__(self, "T", _pose(self.T))

    @property
    def half_extents(self) -> np.ndarray:
        """Local-frame AABB half extents (3,)."""
        return self.size / 2

    def local_inside(self, p) -> np.ndarray:
        """Bool (N,) for local points (N, 3)."""
        return np.all(np.abs(p) <= self.size / 2, axis=-1)

    def local_ray(self, o, d) -> np.ndarray:
        """Entry parameter t >= 0 of local rays ``o + t d`` (inf where missed)."""
        h = self.size / 2
        d = np.asarray(d, float)
        o = np.asarray(o, float)
        tmin = np.full(d.shape[:-1], -np.inf)
        tmax = np.full(d.shape[:-1], np.inf)
        lo, hi = np.empty_like(tmin), np.empty_like(tmin)
        with np.errstate(divide="ignore", invalid="ignore"):
            for k in range(3):  # slab by slab; fmax / fmin skip the NaN of 0 * inf (as nanmax)
                inv = 1.0 / d[..., k]
                np.multiply(-h[k] - o[..., k], inv, out=lo)
                np.multiply(h[k] - o[..., k], inv, out=hi)
                np.fmax(tmin, np.minimum(lo, hi), out=tmin)
                np.fmin(tmax, np.maximum(lo, hi), out=tmax)
        hit = (tmax >= tmin) & (tmax > 0)
        return np.where(hit, np.maximum(tmin, 0.0), np.inf)


@dataclass(frozen=True, eq=False)
class Cylinder:
    """Cylinder of ``radius`` and ``height`` m, axis = local z, centred at pose ``T``."""

    radius: float
    height: float
    T: np.ndarray = field(default_factory=lambda: np.eye(4))

    def __post_init__(self):
        if self.radius <= 0 or self.height <= 0:
            raise InputError(f"cylinder needs radius, height > 0, got {self.radius}, {self.height}")
        object.__setattr__(self, "T", _pose(self.T))

    @property
    def half_extents(self) -> np.ndarray:
        """Local-frame AABB half extents (3,)."""
        return np.array([self.radius, self.radius, self.height / 2])

    def local_inside(self, p) -> np.ndarray:
        """Bool (N,) for local points (N, 3)."""
        r2 = p[..., 0] ** 2 + p[..., 1] ** 2
        return (r2 <= self.radius**2) & (np.abs(p[..., 2]) <= self.height / 2)

    def local_ray(self, o, d) -> np.ndarray:
        """Entry parameter t >= 0 of local rays (inf where missed)."""
        hz = self.height / 2
        a = d[..., 0] ** 2 + d[..., 1] ** 2
        b = 2 * (o[..., 0] * d[..., 0] + o[..., 1] * d[..., 1])
        c = o[..., 0] ** 2 + o[..., 1] ** 2 - self.radius**2
        with np.errstate(divide="ignore", invalid="ignore"):
            disc = b * b - 4 * a * c
            sq = np.sqrt(np.maximum(disc, 0.0))
            s0 = np.where(a > 1e-12, (-b - sq) / (2 * a), np.where(c <= 0, -np.inf, np.inf))
            s1 = np.where(a > 1e-12, (-b + sq) / (2 * a), np.where(c <= 0, np.inf, -np.inf))
            s0 = np.where((a > 1e-12) & (disc < 0), np.inf, s0)
            inv = 1.0 / d[..., 2]
            z1 = (-hz - o[..., 2]) * inv
            z2 = (hz - o[..., 2]) * inv
        zmin = np.where(np.abs(d[..., 2]) > 1e-12, np.minimum(z1, z2), -np.inf)
        zmax = np.where(np.abs(d[..., 2]) > 1e-12, np.maximum(z1, z2), np.inf)
        inz = np.abs(o[..., 2]) <= hz
        zmin = np.where((np.abs(d[..., 2]) <= 1e-12) & ~inz, np.inf, zmin)
        tmin = np.maximum(s0, zmin)
        tmax = np.minimum(s1, zmax)
        hit = (tmax >= tmin) & (tmax > 0)
        return np.where(hit, np.maximum(tmin, 0.0), np.inf)


@dataclass(frozen=True, eq=False)
class Sphere:
    """Sphere of ``radius`` m centred at pose ``T``."""

    radius: float
    T: np.ndarray = field(default_factory=lambda: np.eye(4))

    def __post_init__(self):
        if self.radius <= 0:
            raise InputError(f"sphere radius must be positive, got {self.radius}")
        object.__setattr__(self, "T", _pose(self.T))

    @property
    def half_extents(self) -> np.ndarray:
        """Local-frame AABB half extents (3,)."""
        return np.full(3, float(self.radius))

    def local_inside(self, p) -> np.ndarray:
        """Bool (N,) for local points (N, 3)."""
        return np.sum(p * p, axis=-1) <= self.radius**2

    def local_ray(self, o, d) -> np.ndarray:
        """Entry parameter t >= 0 of local rays (inf where missed)."""
        a = np.sum(d * d, axis=-1)
        b = 2 * np.sum(o * d, axis=-1)
        c = np.sum(o * o, axis=-1) - self.radius**2
        disc = b * b - 4 * a * c
        sq = np.sqrt(np.maximum(disc, 0.0))
        t0 = (-b - sq) / (2 * a)
        t1 = (-b + sq) / (2 * a)
        hit = (disc >= 0) & (t1 > 0)
        return np.where(hit, np.maximum(t0, 0.0), np.inf)


Primitive = Box | Cylinder | Sphere


def world_aabb(prim) -> tuple[np.ndarray, np.ndarray]:
    """World axis-aligned bounds (lo (3,), hi (3,)) m of a primitive."""
    R, p = prim.T[:3, :3], prim.T[:3, 3]
    ext = np.abs(R) @ prim.half_extents
    return p - ext, p + ext


def ray_cast(prims, origin, dirs) -> np.ndarray:
    """First-hit parameter t of world rays ``origin + t * dirs`` against primitives.

    Parameters
    ----------
    prims : sequence of Box / Cylinder / Sphere
    origin : (3,) array, m
    dirs : (N, 3) array (any scale; t is in units of ``|dirs|``)

    Returns
    -------
    t : (N,) array, inf where nothing is hit
    """
    dirs = np.asarray(dirs, float)
    t = np.full(dirs.shape[:-1], np.inf)
    for prim in prims:
        R, p = prim.T[:3, :3], prim.T[:3, 3]
        o_l = R.T @ (np.asarray(origin, float) - p)
        d_l = dirs @ R
        t = np.minimum(t, prim.local_ray(o_l, d_l))
    return t


def inside_any(prims, points) -> np.ndarray:
    """Bool (N,): point (N, 3) lies inside at least one primitive."""
    pts = np.asarray(points, float)
    out = np.zeros(len(pts), dtype=bool)
    for prim in prims:
        R, p = prim.T[:3, :3], prim.T[:3, 3]
        out |= prim.local_inside((pts - p) @ R)
    return out


def _get(spec, name):
    return spec.get(name) if isinstance(spec, dict) else getattr(spec, name, None)


def primitive_from_spec(spec):
    """One primitive from a problem ``ObstacleSpec`` (or an equivalent dict)."""
    kind = str(_get(spec, "type")).lower()
    pose = _get(spec, "pose")
    T = np.eye(4) if pose is None else pose_wxyz_to_matrix(pose)
    if kind == "box":
        return Box(size=_get(spec, "size"), T=T)
    if kind == "cylinder":
        return Cylinder(radius=float(_get(spec, "radius")), height=float(_get(spec, "height")), T=T)
    if kind == "sphere":
        return Sphere(radius=float(_get(spec, "radius")), T=T)
    raise InputError(f"unknown obstacle type {kind!r}; expected box, cylinder or sphere")


def primitives_from_problem(problem) -> list:
    """Ground-truth primitives of ``problem.world.obstacles``."""
    return [primitive_from_spec(s) for s in (problem.world.obstacles or ())]
