"""The map seen from a trajectory: distances, gradients and the NLP's parameter vector.

One pass over the evaluation points (knots and midpoints) of knots Q (N, 9) gives the
robot's sphere centres, their distances and gradients in the 3-D field, the footprint
circles' in the base band's 2-D field and the self-collision clearances at the knots
(:class:`FieldData`). The SCP loop (:mod:`wbmp.planning.optimise.trajopt`) uses it twice:
to accept an iterate on the true fields (:meth:`FieldData.slacks`) and to linearise the
distance constraints for the next solve (:func:`pack_parameters`) — at the same Q, so
computed once. Everything is vectorised over points and slots (no Python loop per point).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbmp.perception.costmap import footprint_points
from wbmp.planning.core.context import PlanningContext

#: self-collision clearance (m) the optimiser keeps between capsule pairs
SELF_MARGIN = 0.01


def eval_points(Q) -> np.ndarray:
    """Knots and midpoints (2N - 1, 9) where collisions are checked."""
    mid = 0.5 * (Q[1:] + Q[:-1])
    out = np.empty((2 * len(Q) - 1, Q.shape[1]))
    out[0::2], out[1::2] = Q, mid
    return out


@dataclass(frozen=True)
class FieldData:
    """Distances at the M = 2N - 1 evaluation points of knots ``Q`` (N, 9).

    Attributes
    ----------
    Q : ndarray (N, 9)
    centres : ndarray (M, S, 3)
        World sphere centres, m.
    d, grad : ndarray (M, S), (M, S, 3)
        3-D field value (m) and gradient at the centres.
    feet : ndarray (M, C, 2)
        World footprint circle centres, m.
    d2, grad2 : ndarray (M, C), (M, C, 2)
        Base-band 2-D field value (m) and gradient at the footprint centres.
    selfd : ndarray (N, P + B)
        Self-collision clearances at the knots (capsule pairs, then arm spheres against
        the base box), m.
    """

    Q: np.ndarray
    centres: np.ndarray
    d: np.ndarray
    grad: np.ndarray
    feet: np.ndarray
    d2: np.ndarray
    grad2: np.ndarray
    selfd: np.ndarray

    @classmethod
    def at(cls, ctx: PlanningContext, Q) -> FieldData:
        """Evaluate the fields and the kinematics at knots ``Q`` (N, 9)."""
        Q = np.asarray(Q, float)
        P = eval_points(Q)
        C = ctx.kin.sphere_centres_batch(P)  # (M, S, 3)
        d, g = ctx.sdf.query_with_gradient(C.reshape(-1, 3))
        feet = footprint_points(ctx.robot.footprint_circles, P[:, :3])  # (M, C, 2)
        d2, g2 = ctx.costmap.query_with_gradient(feet.reshape(-1, 2))
        return cls(
            Q,
            C,
            d.reshape(C.shape[:2]),
            g.reshape(C.shape),
            feet,
            d2.reshape(feet.shape[:2]),
            g2.reshape(feet.shape),
            ctx.kin.self_distances_batch(Q),
        )

    def slacks(self, ctx: PlanningContext, margin: float = 0.0) -> dict:
        """Slack (m, >= 0 when satisfied) of every collision constraint, ``margin`` (m) added
        to the clearances: ``spheres`` (M, S), ``circles`` (M, C), ``self`` (M, P + B) (the
        midpoint rows of ``self`` are 1: self-collision is constrained at the knots)."""
        robot = ctx.robot
        circles = robot.footprint_circles
        selfd = np.ones((len(self.d), self.selfd.shape[1]))
        selfd[0::2] = self.selfd
        return {
            "spheres": self.d - robot.sphere_radii - (ctx.sphere_clearance + margin),
            "circles": self.d2 - circles[:, 2] - (ctx.circle_clearance + margin),
            "self": selfd - SELF_MARGIN,
        }


def constraint_slacks(ctx: PlanningContext, Q) -> dict:
    """Slack (m, >= 0 when satisfied) of every collision constraint at knots Q (N, 9)
    (:meth:`FieldData.slacks`)."""
    return FieldData.at(ctx, Q).slacks(ctx)


def _ranked(slack, members, n_slots: int) -> np.ndarray:
    """Indices (M, n_slots) of the ``n_slots`` smallest-slack entries of ``members`` per
    row of ``slack`` (M, S), smallest first; -1 where ``members`` has too few."""
    M = len(slack)
    out = np.full((M, n_slots), -1, int)
    if len(members) == 0 or n_slots == 0:
        return out
    order = np.argsort(slack[:, members], axis=1, kind="stable")[:, :n_slots]
    out[:, : order.shape[1]] = members[order]
    return out


def _sphere_block(nlp, fd: FieldData, ctx, clearance: float) -> np.ndarray:
    """Sphere-slot parameters (M, n_sphere_slots, 7): local centre (3), gradient (3) and
    ``k = d0 - g·c0 - r - clearance``; unused slots ``(0, …, 0, 1)``."""
    r = ctx.robot.sphere_radii
    slack = fd.d - r - clearance
    sf = np.array(nlp.sphere_frame)
    slots = nlp.sphere_slots
    M = len(fd.d)
    sel = np.full((M, len(slots)), -1, int)
    for f in dict.fromkeys(slots):
        cols = [i for i, s in enumerate(slots) if s == f]
        sel[:, cols] = _ranked(slack, np.flatnonzero(sf == f), len(cols))
    used = sel >= 0
    j = np.where(used, sel, 0)
    rows = np.arange(M)[:, None]
    g, c = fd.grad[rows, j], fd.centres[rows, j]  # (M, K, 3)
    k = fd.d[rows, j] - np.einsum("mki,mki->mk", g, c) - r[j] - clearance
    out = np.concatenate([nlp.sphere_local[j], g, k[..., None]], axis=2)
    out[~used] = np.r_[np.zeros(6), 1.0]
    return out


def _circle_block(nlp, fd: FieldData, ctx, clearance: float) -> np.ndarray:
    """Footprint-slot parameters (M, n_circle_slots, 5): local centre (2), gradient (2), k."""
    circles = ctx.robot.footprint_circles
    slack = fd.d2 - circles[:, 2] - clearance
    n = nlp.layout.circles
    j = np.argsort(slack, axis=1, kind="stable")[:, :n]
    rows = np.arange(len(slack))[:, None]
    g, p = fd.grad2[rows, j], fd.feet[rows, j]
    k = fd.d2[rows, j] - np.einsum("mki,mki->mk", g, p) - circles[j, 2] - clearance
    out = np.concatenate([circles[j, :2], g, k[..., None]], axis=2)
    if out.shape[1] < n:  # fewer circles than slots: always-satisfied rows
        pad = np.tile(np.r_[np.zeros(4), 1.0], (len(out), n - out.shape[1], 1))
        out = np.concatenate([out, pad], axis=1)
    return out


def _box_block(nlp, fd: FieldData, ctx) -> np.ndarray:
    """Base-box slot parameters (N, n_box_slots, 4) at the knots: the closest arm sphere of
    each slot's frame, its local centre (3) and radius."""
    kin, r = ctx.kin, ctx.robot.sphere_radii
    sf = np.array(nlp.sphere_frame)
    box = np.asarray(kin.box_spheres)
    dist = fd.selfd[:, len(kin.pairs) :]  # (N, B)
    out = np.empty((len(dist), len(nlp.box_slots), 4))
    for s, f in enumerate(nlp.box_slots):
        idx = np.flatnonzero(sf[box] == f)
        i = box[idx[np.argmin(dist[:, idx], axis=1)]]
        out[:, s, :3], out[:, s, 3] = nlp.sphere_local[i], r[i]
    return out


def _self_block(nlp, fd: FieldData) -> np.ndarray:
    """Self-collision pool parameters (N, n_self, n_pairs + 1) at the knots: one-hot of the
    pairs with the smallest clearances, offset 0 (nothing when the rows are per pair)."""
    pt = nlp.point
    N = len(fd.selfd)
    if pt.self_pool is None:
        return np.empty((N, 0))
    j = np.argsort(fd.selfd[:, : pt.n_pairs], axis=1, kind="stable")[:, : pt.n_self]
    out = np.zeros((N, pt.n_self, pt.n_pairs + 1))
    out[np.arange(N)[:, None], np.arange(pt.n_self)[None], j] = 1.0
    return out


def goal_parameters(goal, Q, mu: float) -> np.ndarray:
    """The goal piece's parameters and the rest: target position (3), rotation (9,
    column-major), cos tolerance, base goal (3), the linearisation point Q (9N) and the
    proximal weight ``mu``."""
    pos = np.zeros(3) if goal.position is None else np.asarray(goal.position, float)
    R = np.eye(3) if goal.rotation is None else np.asarray(goal.rotation, float)
    cos_tol = 1.0 + 2.0 * np.cos(0.9 * goal.orientation_tolerance)
    base = (
        np.zeros(3) if goal.base is None else np.array([0.0 if v is None else v for v in goal.base])
    )
    return np.concatenate([pos, R.ravel(order="F"), [cos_tol], base, np.ravel(Q), [mu]])


def pack_parameters(
    ctx: PlanningContext, nlp, Q, goal, mu: float, margin: float = 0.0, fields=None, tangent=None
) -> np.ndarray:
    """Parameter vector of :class:`~.nlp.CompiledNlp` linearised at knots Q (N, 9).

    Each slot takes the most critical sphere / circle of its frame at the evaluation
    point, each box slot the arm sphere of its frame closest to the base box; unused
    slots get constraints that always hold. ``margin`` (m) tightens the linearised
    distance constraints against linearisation error. ``fields``: the
    :class:`FieldData` at Q when already computed. ``tangent``: the start-tangent rows'
    parameters (:func:`wbmp.planning.optimise.start_tangent.parameters`), last, when the
    NLP has them.
    """
    fd = FieldData.at(ctx, Q) if fields is None else fields
    N = len(fd.Q)
    sph = _sphere_block(nlp, fd, ctx, ctx.sphere_clearance + margin)
    cir = _circle_block(nlp, fd, ctx, ctx.circle_clearance + margin)
    box = _box_block(nlp, fd, ctx)
    knots = np.concatenate(
        [
            sph[0::2].reshape(N, -1),
            cir[0::2].reshape(N, -1),
            box.reshape(N, -1),
            _self_block(nlp, fd).reshape(N, -1),
        ],
        axis=1,
    )
    mids = np.concatenate([sph[1::2].reshape(N - 1, -1), cir[1::2].reshape(N - 1, -1)], axis=1)
    vec = np.concatenate([knots.ravel(), mids.ravel(), goal_parameters(goal, fd.Q, mu)])
    if tangent is not None:
        vec = np.concatenate([vec, np.asarray(tangent, float).ravel()])
    if vec.size != nlp.np:
        raise RuntimeError(f"parameter layout mismatch: {vec.size} != {nlp.np}")
    return vec
