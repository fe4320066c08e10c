"""Exact contact tests of the judge, for the poses where sampling cannot decide.

Sampled distances (:mod:`wbmp.judge.shapes`) are upper bounds on the clearance,
off by at most the sampling's covering radius ``h`` (every signed distance is
1-Lipschitz). Where a sampled value lies in ``[-tol, h + tol]`` these tests
decide exactly:

* **box against a convex polytope** (an obstacle box, a map cell's cube, the
  prism inscribed in a cylinder): the separating-axis test on the face normals
  of both and the cross products of their edges. Its largest separation is the
  exact negative penetration depth when the two overlap (the minimum
  translation direction of two polytopes is one of those axes; Gottschalk,
  Lin & Manocha, "OBBTree", SIGGRAPH 1996; van den Bergen, "Collision Detection
  in Interactive 3D Environments", 2003, §4) and a lower bound on the distance
  when they do not;
* **capsule or sphere against any convex obstacle**: the obstacle's exact signed
  distance along the capsule's segment is convex, so golden-section search
  finds its minimum (to :data:`GOLDEN_ITER` iterations, < 1e-6 m), minus the radius.

A cylinder is replaced by the prism on the regular polygon inscribed in it, with
enough sides that the polygon is within :func:`cylinder_sides`' ``error`` of
the circle; the judge subtracts that error from its contact tolerance.
"""

from __future__ import annotations

import numpy as np

#: golden-section iterations on a capsule segment (0.618^40 of 0.5 m: 2e-9 m)
GOLDEN_ITER = 40
_PHI = (np.sqrt(5.0) - 1.0) / 2.0


def golden_min(f, lo, hi, iters: int = GOLDEN_ITER) -> np.ndarray:
    """Minimum (n,) of convex functions f(z (n,)) -> (n,) over z in [lo (n,), hi (n,)]."""
    a, b = np.array(lo, float), np.array(hi, float)
    for _ in range(iters):
        c, d = b - _PHI * (b - a), a + _PHI * (b - a)
        left = f(c) < f(d)
        a, b = np.where(left, a, c), np.where(left, d, b)
    return np.minimum(np.minimum(f(a), f(b)), f(0.5 * (a + b)))


def segment_clearance(sdf, c, axis, half_length, radius) -> np.ndarray:
    """Exact clearance (n,) of capsules (centre c (n, 3), unit axis (n, 3), half length,
    radius m) to one convex obstacle whose signed distance is ``sdf(W (n, 3)) -> (n,)``."""
    c, axis = np.asarray(c, float), np.asarray(axis, float)
    n = len(c)
    if half_length <= 0.0:
        return sdf(c) - radius
    f = lambda z: sdf(c + z[:, None] * axis)  # noqa: E731
    return golden_min(f, np.full(n, -half_length), np.full(n, half_length)) - radius


def box_box_separation(hA, RA, pA, hB, RB, pB) -> np.ndarray:
    """Separating-axis value (n,) of box pairs: > 0 a lower bound on their distance,
    <= 0 exactly minus their penetration depth (m).

    Parameters
    ----------
    hA, hB : ndarray (n, 3) or (3,)
        Half extents.
    RA, RB : ndarray (n, 3, 3)
        Rotations (columns: the box axes in world).
    pA, pB : ndarray (n, 3)
        Centres in world.
    """
    RA, RB = np.asarray(RA, float), np.asarray(RB, float)
    n = len(RA)
    hA = np.broadcast_to(np.asarray(hA, float), (n, 3))
    hB = np.broadcast_to(np.asarray(hB, float), (n, 3))
    a, b = np.swapaxes(RA, 1, 2), np.swapaxes(RB, 1, 2)  # rows: the axes
    cross = np.cross(a[:, :, None, :], b[:, None, :, :]).reshape(n, 9, 3)
    axes = np.concatenate([a, b, cross], axis=1)  # (n, 15, 3)
    norm = np.linalg.norm(axes, axis=2)
    ok = norm > 1e-9
    axes = axes / np.where(ok, norm, 1.0)[..., None]
    rA = np.einsum("nk,nak->na", hA, np.abs(np.einsum("nad,nkd->nak", axes, a)))
    rB = np.einsum("nk,nak->na", hB, np.abs(np.einsum("nad,nkd->nak", axes, b)))
    gap = np.abs(np.einsum("nad,nd->na", axes, np.asarray(pB, float) - pA)) - rA - rB
    return np.where(ok, gap, -np.inf).max(axis=1)


def cylinder_sides(radius: float, error: float) -> int:
    """Sides of the regular polygon inscribed in a circle of ``radius`` within ``error`` m."""
    if error >= radius:
        return 8
    return max(8, int(np.ceil(np.pi / np.arccos(1.0 - error / radius))))


class Polytope:
    """A convex polytope in world: vertices (K, 3), face normals (F, 3), edge directions (E, 3)."""

    def __init__(self, vertices, normals, edges):
        self.vertices = np.asarray(vertices, float)
        self.normals = _unit(np.asarray(normals, float))
        self.edges = _unit(np.asarray(edges, float))

    @classmethod
    def cylinder_prism(cls, radius, half_height, R, p, error):
        """The prism on the polygon inscribed in a cylinder (axis R[:, 2], centre p)."""
        n = cylinder_sides(radius, error)
        n += n % 2  # even: opposite faces and edges are parallel, half of them suffice
        a = 2 * np.pi * np.arange(n) / n
        ring = np.stack([radius * np.cos(a), radius * np.sin(a), np.zeros(n)], 1)
        V = np.concatenate([ring + [0, 0, -half_height], ring + [0, 0, half_height]])
        mid = a + np.pi / n
        side_normals = np.stack([np.cos(mid), np.sin(mid), np.zeros(n)], 1)
        edge_dirs = np.stack([-np.sin(mid), np.cos(mid), np.zeros(n)], 1)
        R, p = np.asarray(R, float), np.asarray(p, float)
        normals = np.concatenate([side_normals[: n // 2], [[0, 0, 1.0]]]) @ R.T
        edges = np.concatenate([edge_dirs[: n // 2], [[0, 0, 1.0]]]) @ R.T
        return cls(V @ R.T + p, normals, edges)


def box_polytope_separation(h, R, p, poly: Polytope) -> np.ndarray:
    """Separating-axis value (n,) of boxes (half extents h (3,), rotations R (n, 3, 3),
    centres p (n, 3)) against one polytope (meaning as in :func:`box_box_separation`)."""
    R, p = np.asarray(R, float), np.asarray(p, float)
    n = len(R)
    a = np.swapaxes(R, 1, 2)  # (n, 3, 3) rows: box axes
    E = poly.edges
    cross = np.cross(a[:, :, None, :], E[None, None, :, :]).reshape(n, -1, 3)
    axes = np.concatenate([a, np.broadcast_to(poly.normals, (n, *poly.normals.shape)), cross], 1)
    norm = np.linalg.norm(axes, axis=2)
    ok = norm > 1e-9
    axes = axes / np.where(ok, norm, 1.0)[..., None]
    rA = np.einsum("k,nak->na", np.asarray(h, float), np.abs(np.einsum("nad,nkd->nak", axes, a)))
    proj = np.einsum("nad,vd->nav", axes, poly.vertices)  # (n, A, K)
    cen = np.einsum("nad,nd->na", axes, p)
    gap = np.maximum(proj.min(axis=2) - cen, cen - proj.max(axis=2)) - rA
    return np.where(ok, gap, -np.inf).max(axis=1)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)
