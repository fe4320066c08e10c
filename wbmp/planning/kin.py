"""Numeric kinematics for the planner: batched FK and Jacobians from the CasADi model.

Built once per robot (:func:`planner_kinematics` caches it) and reused across
problems; the functions hold no map data.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from wbmp.robot import Robot


@dataclass(frozen=True)
class PlannerKinematics:
    """CasADi functions of q (9,) used by the goal search, the optimiser and the checks.

    Attributes
    ----------
    centres : casadi.Function
        ``q -> (S x 3)`` world sphere centres, m.
    centres_jac : casadi.Function
        ``q -> (3S x 9)`` Jacobian of the row-major flattened centres.
    tool : casadi.Function
        ``q -> (4 x 4)`` tool pose.
    tool_jac : casadi.Function
        ``q -> (12 x 9)`` Jacobian of ``vec(T[:3, :])`` (column-major R then p).
    """

    robot: Robot
    centres: ca.Function
    centres_jac: ca.Function
    tool: ca.Function
    tool_pos_jac: ca.Function
    self_dist: ca.Function
    self_dist_jac: ca.Function
    pairs: np.ndarray
    box_spheres: np.ndarray

    def sphere_centres_batch(self, Q) -> np.ndarray:
        """World sphere centres (K, S, 3) for configurations Q (K, 9)."""
        Q = np.atleast_2d(Q)
        out = np.asarray(_mapped(self.centres, len(Q))(Q.T))  # (S, 3K): [C(q_1) ... C(q_K)]
        S = self.centres.size1_out(0)
        return out.reshape(S, len(Q), 3).transpose(1, 0, 2)

    def sphere_jacobians(self, q) -> np.ndarray:
        """Sphere centre Jacobians (S, 3, 9) at q (9,)."""
        S = self.centres.size1_out(0)
        J = np.asarray(self.centres_jac(q))  # rows ordered as vec(C) column-major
        return J.reshape(3, S, 9).transpose(1, 0, 2)

    def self_distances(self, q) -> np.ndarray:
        """Self-collision clearances (P + B,) at q: sphere pairs, then spheres vs base box, m."""
        return np.asarray(self.self_dist(q)).ravel()

    def self_distance_jacobian(self, q) -> np.ndarray:
        """Jacobian (P + B, 9) of :meth:`self_distances`."""
        return np.asarray(self.self_dist_jac(q))

    def tool_pose(self, q) -> np.ndarray:
        """Tool pose (4, 4) at q (9,)."""
        return np.asarray(self.tool(q))

    def tool_position_jacobian(self, q) -> np.ndarray:
        """Jacobian (3, 9) of the tool position."""
        return np.asarray(self.tool_pos_jac(q))


@functools.lru_cache(maxsize=64)
def _mapped(fn: ca.Function, n: int) -> ca.Function:
    return fn.map(n)


@functools.lru_cache(maxsize=4)
def planner_kinematics(robot: Robot) -> PlannerKinematics:
    """Build (once per robot) the planner's kinematics functions."""
    ck = robot.casadi
    q = ca.SX.sym("q", robot.nq)
    C = ck.sphere_centres(q)
    T = ck.tool_pose(q)
    centres_jac = ca.Function("centres_jac", [q], [ca.jacobian(ca.vec(C), q)])
    tool_pos_jac = ca.Function("tool_pos_jac", [q], [ca.jacobian(T[:3, 3], q)])
    pairs = np.array(robot.self_collision_pairs, int).reshape(-1, 2)
    groups = np.array(robot.sphere_groups)
    box_spheres = np.flatnonzero(np.isin(groups, robot.box_pairs))
    d = self_distance_expr(robot, ck.base_sphere_local(q), pairs, box_spheres)
    self_dist = ca.Function("self_dist", [q], [d])
    self_dist_jac = ca.Function("self_dist_jac", [q], [ca.jacobian(d, q)])
    return PlannerKinematics(
        robot,
        ck.sphere_centres,
        centres_jac,
        ck.tool_pose,
        tool_pos_jac,
        self_dist,
        self_dist_jac,
        pairs,
        box_spheres,
    )


def box_signed_distance(p, lo, hi, eps: float = 1e-9):
    """Smooth-ish signed distance (SX) from point ``p`` (3,) to the box [lo, hi], m."""
    c = ca.DM((np.asarray(lo) + np.asarray(hi)) / 2)
    h = ca.DM((np.asarray(hi) - np.asarray(lo)) / 2)
    q = ca.fabs(p - c) - h
    outside = ca.sqrt(ca.sumsqr(ca.fmax(q, 0)) + eps)
    inside = ca.fmin(ca.mmax(q), 0)
    return outside + inside


def self_distance_expr(robot: Robot, local_centres, pairs, box_spheres):
    """Self-collision clearances (SX column): sphere pairs, then spheres vs the base box.

    ``local_centres`` (S x 3) are the sphere centres in base_link; clearance is
    the surface distance (centre distance minus radii), m.
    """
    r = robot.sphere_radii
    out = []
    for i, j in pairs:
        dv = local_centres[int(i), :] - local_centres[int(j), :]
        out.append(ca.sqrt(ca.sumsqr(dv) + 1e-12) - r[i] - r[j])
    lo, hi = robot.base_box
    for i in box_spheres:
        out.append(box_signed_distance(local_centres[int(i), :].T, lo, hi) - r[i])
    return ca.vertcat(*out)
