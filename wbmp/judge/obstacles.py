"""One true primitive (box, cylinder, sphere) as an obstacle of the judge.

Its closed-form signed distance (:mod:`wbmp.judge.shapes`) serves the sampled
clearance; :meth:`PrimitiveObstacle.exact` decides contact exactly for a robot
geometry (:mod:`wbmp.judge.exact`).
"""

from __future__ import annotations

import numpy as np

from wbmp.judge.exact import (
    Polytope,
    box_box_separation,
    box_polytope_separation,
    segment_clearance,
)
from wbmp.judge.shapes import Shape, primitive_shape

#: how far (m) the polygon inscribed in a cylinder may lie inside the circle
CYLINDER_ERROR = 5e-5


class PrimitiveObstacle:
    """A ground-truth primitive posed in world.

    Parameters
    ----------
    prim : wbmp.perception.Box / Cylinder / Sphere
        With ``T`` (4, 4) its pose in world.
    name : str
        How violations name it.
    """

    def __init__(self, prim, name: str):
        self.name = str(name)
        self.shape = primitive_shape(prim)
        T = np.asarray(prim.T, float)
        self.R, self.p = T[:3, :3].copy(), T[:3, 3].copy()
        self.poly = None
        if self.shape.kind == "cylinder":
            r, hh = self.shape.size
            self.poly = Polytope.cylinder_prism(r, hh, self.R, self.p, CYLINDER_ERROR)

    @property
    def error(self) -> float:
        """How much shallower (m) than the truth :meth:`exact` may find a contact."""
        return CYLINDER_ERROR if self.poly is not None else 0.0

    def sdf(self, W) -> np.ndarray:
        """Signed distance (N,) of world points W (N, 3), m."""
        return self.shape.sdf((np.asarray(W, float) - self.p) @ self.R)

    def may_be_inside(self, shape: Shape, R, p) -> np.ndarray:
        """(n,) bool: the primitive's centre lies inside the robot box at (R, p)."""
        local = np.einsum("nji,nj->ni", R, self.p - p)
        return shape.sdf(local) < 0.0

    def exact(self, shape: Shape, R, p) -> np.ndarray:
        """(n,) m: exactly the clearance where <= 0, else a lower bound (robot geometry
        ``shape`` at rotations R (n, 3, 3), positions p (n, 3))."""
        n = len(R)
        if shape.kind in ("capsule", "sphere"):
            r = shape.size[0]
            L = shape.size[1] if shape.kind == "capsule" else 0.0
            return segment_clearance(self.sdf, p, R[:, :, 2], L, r)
        k = self.shape.kind
        if k == "sphere":
            local = np.einsum("nji,nj->ni", R, self.p - p)
            return shape.sdf(local) - self.shape.size[0]
        if k == "box":
            Rb = np.broadcast_to(self.R, (n, 3, 3))
            pb = np.broadcast_to(self.p, (n, 3))
            return box_box_separation(shape.size, R, p, self.shape.size, Rb, pb)
        return box_polytope_separation(shape.size, R, p, self.poly)
