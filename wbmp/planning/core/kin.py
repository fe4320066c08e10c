"""Numeric kinematics for the planner: batched FK and Jacobians from the CasADi model.

Built once per robot (:func:`planner_kinematics` caches it) and reused across
problems; the functions hold no map data.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from wbmp.planning.core.selfcollision import capsule_clearances, capsule_pairs
from wbmp.robot import Robot
from wbmp.robot.casadi_kin import frame_transforms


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
    pairs: list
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
        """Self-collision clearances (P + B,) at q, m: capsule pairs (:attr:`pairs`), then
        the arm spheres :attr:`box_spheres` against the base box."""
        return np.asarray(self.self_dist(q)).ravel()

    def self_distances_batch(self, Q) -> np.ndarray:
        """:meth:`self_distances` (K, P + B) for configurations Q (K, 9)."""
        Q = np.atleast_2d(Q)
        return np.asarray(_mapped(self.self_dist, len(Q))(Q.T)).T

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
    groups = np.array(robot.sphere_groups)
    box_spheres = np.flatnonzero(np.isin(groups, robot.box_pairs))
    pairs = capsule_pairs(robot)
    d = self_distance_expr(robot, q, ck.base_sphere_local(q), pairs, box_spheres)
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


def joint_transforms(model, q):
    """Callable ``j -> (R, p)``: world pose (SX) of pinocchio joint ``j`` at symbolic q."""
    tf = frame_transforms(model, q)
    fid = {f.name: i for i, f in enumerate(model.frames)}
    return lambda j: tf[fid[model.names[j]]]


def box_signed_distance(p, lo, hi, eps: float = 1e-9):
    """Smooth-ish signed distance (SX) from point ``p`` (3,) to the box [lo, hi], m."""
    c = ca.DM((np.asarray(lo) + np.asarray(hi)) / 2)
    h = ca.DM((np.asarray(hi) - np.asarray(lo)) / 2)
    q = ca.fabs(p - c) - h
    outside = ca.sqrt(ca.sumsqr(ca.fmax(q, 0)) + eps)
    inside = ca.fmin(ca.mmax(q), 0)
    return outside + inside


def self_distance_expr(robot: Robot, q, local_centres, pairs, box_spheres):
    """Self-collision clearances (SX column), m: capsule pairs (exact segment distances),
    then the arm spheres against the base box (``local_centres`` (S x 3) in base_link)."""
    d_caps = capsule_clearances(robot, joint_transforms(robot.model, q), pairs)
    r = robot.sphere_radii
    lo, hi = robot.base_box
    d_box = [box_signed_distance(local_centres[int(i), :].T, lo, hi) - r[i] for i in box_spheres]
    return ca.vertcat(d_caps, *d_box)
