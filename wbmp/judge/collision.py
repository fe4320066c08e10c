"""Clearance of the posed URDF collision geometry to obstacles, sampled then decided exactly.

Nothing here comes from the planner (no coal distance query, no SDF, no spheres,
no voxel mesh; :mod:`wbmp.planning` is never imported). Per robot geometry
(boxes, capsules, spheres of the URDF, posed by pinocchio) and obstacle
(a true primitive of :mod:`wbmp.judge.obstacles`, or the map's occupied cells
of :mod:`wbmp.judge.voxels`):

1. poses whose lower bound (the obstacle's distance at the geometry's centre
   minus its bounding radius) reaches ``far`` are skipped;
2. the others get a sampled clearance: the obstacle's signed distance at points
   of the geometry (a sphere's centre; a capsule's segment every 5 mm; a box's
   surface, coarse 10 cm points first, then the 2 cm points wherever a 2 cm
   point could come within the ambiguity band), minus the radius. A sampled
   value is an upper bound on the clearance, off by at most the sampling's
   covering radius ``h`` (:attr:`RobotGeometry.cover`);
3. poses whose sampled value lies in ``[-tol, h + tol]`` — and, for a box, the
   poses where an obstacle could lie wholly inside it — are decided exactly
   (:mod:`wbmp.judge.exact`): below ``-tol`` the sampled value is a real
   penetration already, above ``h + tol`` there is none.

A clearance below ``-tol`` is contact. Self-collision is pinocchio's
``computeDistances`` on the URDF's collision pairs at every checked pose.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from scipy.spatial import cKDTree

from wbmp.judge.shapes import (
    SEGMENT_STEP,
    SURFACE_STEP,
    box_surface_points,
    probe_points,
    urdf_shape,
)

#: spacing of the coarse surface points of a box, m
COARSE = 0.1


class RobotGeometry:
    """The robot's URDF collision geometry as closed-form shapes, posed by pinocchio.

    Attributes
    ----------
    names : list of str
    shapes : list of Shape
    rho : ndarray (G,)
        Bounding radius of each geometry about its frame origin, m.
    cover : ndarray (G,)
        Largest distance (m) from a point of the geometry's surface (a capsule's
        segment) to its nearest sample point.
    """

    def __init__(self, robot):
        self.robot = robot
        gm = robot.collision_model
        self.names = [g.name for g in gm.geometryObjects]
        self.shapes = [urdf_shape(g.geometry) for g in gm.geometryObjects]
        self.rho = np.array([s.bounding_radius for s in self.shapes])
        self.probes = [probe_points(s) for s in self.shapes]
        self.coarse = [
            box_surface_points(s.size, COARSE) if s.kind == "box" else None for s in self.shapes
        ]
        self.parents = [self._parents(g) for g in range(len(self.shapes))]
        self.cover = np.array([_cover(s) for s in self.shapes])
        self.has_pairs = len(gm.collisionPairs) > 0

    def _parents(self, g):
        """Nearest coarse point of each fine point of box ``g`` and their distance."""
        if self.coarse[g] is None:
            return None

        gap, parent = cKDTree(self.coarse[g]).query(self.probes[g][0])
        return parent, gap

    def placements(self, Q, self_distance: bool = False):
        """Rotations (M, G, 3, 3), translations (M, G, 3) of the geometry at Q (M, 9), and the
        smallest self-collision distance (M,) m of each pose (inf unless ``self_distance``)."""
        robot = self.robot
        gm = robot.collision_model
        gd = pin.GeometryData(gm)
        data = robot.model.createData()
        G = len(self.shapes)
        R = np.empty((len(Q), G, 3, 3))
        p = np.empty((len(Q), G, 3))
        selfd = np.full(len(Q), np.inf)
        for i, q in enumerate(Q):
            pin.framesForwardKinematics(robot.model, data, q)
            pin.updateGeometryPlacements(robot.model, data, gm, gd)
            for k in range(G):
                R[i, k], p[i, k] = gd.oMg[k].rotation, gd.oMg[k].translation
            if self_distance and self.has_pairs:
                pin.computeDistances(gm, gd)
                selfd[i] = min(r.min_distance for r in gd.distanceResults)
        return R, p, selfd

    def densify(self, t, Q, max_travel: float):
        """Linear sub-samples of the motion (t (N,), Q (N, 9)) so that no point of the
        geometry moves more than ``max_travel`` m between two consecutive poses.

        Returns
        -------
        t, Q : ndarray (M,), (M, 9)
            The dense motion (the samples included).
        """
        R, p, _ = self.placements(Q)
        if len(Q) < 2:
            return t, Q
        dR = np.einsum("mgji,mgjk->mgik", R[:-1], R[1:])  # relative rotation R0^T R1
        ang = np.arccos(np.clip((np.trace(dR, axis1=2, axis2=3) - 1) / 2, -1, 1))
        move = (np.linalg.norm(np.diff(p, axis=0), axis=2) + ang * self.rho).max(axis=1)
        n = np.maximum(np.ceil(move / max_travel).astype(int), 1)
        k = np.repeat(np.arange(len(n)), n)
        f = (np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n) + 1) / np.repeat(n, n)
        Qd = Q[k] + f[:, None] * (Q[k + 1] - Q[k])
        td = t[k] + f * (t[k + 1] - t[k])
        return np.r_[t[:1], td], np.concatenate([Q[:1], Qd])


def _cover(shape) -> float:
    """Covering radius (m) of a shape's probe points (see :class:`RobotGeometry`)."""
    if shape.kind == "sphere":
        return 0.0
    if shape.kind == "capsule":
        return 0.5 * SEGMENT_STEP + 1e-9
    return SURFACE_STEP * np.sqrt(0.5) + 1e-9  # the middle of a grid square on a face


def clearance(geom: RobotGeometry, g: int, obstacle, R, p, tol: float, far: float):
    """Clearance (n,) m, capped at ``far``, of geometry ``g`` at poses (R (n, 3, 3), p (n, 3))
    to ``obstacle``; exact wherever it is within ``[-tol, cover + tol]``."""
    out = np.full(len(R), far)
    lower = obstacle.sdf(p) - geom.rho[g]
    idx = np.flatnonzero(lower < far)
    if not len(idx):
        return out
    shape = geom.shapes[g]
    band = geom.cover[g] + tol
    if shape.kind == "box":
        d = _box_surface(geom, g, obstacle, R[idx], p[idx], band)
    else:
        pts, off = geom.probes[g]
        d = _probe(obstacle, pts, R[idx], p[idx]) - off
    amb = (d >= -tol) & (d <= band)
    if shape.kind == "box":
        amb |= obstacle.may_be_inside(shape, R[idx], p[idx]) & (d > -tol)
    if amb.any():
        j = np.flatnonzero(amb)
        v = obstacle.exact(shape, R[idx[j]], p[idx[j]])
        d[j] = np.where(v <= 0.0, v, np.maximum(d[j], v))
    out[idx] = np.minimum(d, far)
    return out


def _chunks(n, per, budget=400_000):
    step = max(1, budget // max(per, 1))
    return [slice(i, min(i + step, n)) for i in range(0, n, step)]


def _probe(obstacle, pts, R, p, per_point=False):
    """Obstacle distance (n,) of points (P, 3) posed at each (R (n, 3, 3), p (n, 3)); with
    ``per_point`` every point's (n, P)."""
    out = np.empty((len(R), len(pts))) if per_point else np.empty(len(R))
    for c in _chunks(len(R), len(pts)):
        W = np.einsum("mij,pj->mpi", R[c], pts) + p[c][:, None]
        v = obstacle.sdf(W.reshape(-1, 3)).reshape(len(W), -1)
        out[c] = v if per_point else v.min(axis=1)
    return out


def _box_surface(geom, g, obstacle, R, p, band):
    """Sampled clearance (n,) of box ``g``: the fine surface points' minimum wherever a
    fine point could be below ``band`` (its coarse parent's value minus their distance,
    signed distances being 1-Lipschitz), the coarse points' elsewhere (then >= band)."""
    cpts, fpts = geom.coarse[g], geom.probes[g][0]
    parent, gap = geom.parents[g]
    V = _probe(obstacle, cpts, R, p, per_point=True)  # (n, Pc)
    d = V.min(axis=1)
    for c in _chunks(len(R), len(fpts)):
        lb = V[c][:, parent] - gap  # (m, Pf)
        m, f = np.nonzero(lb < band)
        if not len(m):
            continue
        j = np.arange(len(R))[c][m]
        W = np.einsum("nij,nj->ni", R[j], fpts[f]) + p[j]
        np.minimum.at(d, j, obstacle.sdf(W))
    return d
