"""Everything one IK step needs at a configuration, evaluated in one pass.

Tool pose and its Jacobian, the arm's collision-sphere centres and their
Jacobians come from pinocchio (one forward pass and one Jacobian pass, a few
microseconds); the self-collision clearances and their Jacobian from one
CasADi call (the planner's capsule-pair expressions, :mod:`wbmp.planning.core.kin`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pinocchio as pin

from wbmp.planning.core.kin import planner_kinematics
from wbmp.robot.robot import frame_pose


@dataclass(frozen=True)
class ReachState:
    """Kinematic quantities at one configuration q (9,).

    Attributes
    ----------
    tool : ndarray (4, 4)
        World pose of the tool frame.
    tool_jac : ndarray (6, 9)
        World-aligned tool Jacobian (linear rows first).
    centres : ndarray (S_arm, 3)
        World centres of the arm's collision spheres, m.
    centres_jac : ndarray (S_arm, 3, 9)
        Their Jacobians, m/rad or m/m.
    self_dist : ndarray (P,)
        Self-collision clearances (capsule pairs, then arm spheres to the base box), m.
    self_jac : ndarray (P, 9)
    """

    tool: np.ndarray
    tool_jac: np.ndarray
    centres: np.ndarray
    centres_jac: np.ndarray
    self_dist: np.ndarray
    self_jac: np.ndarray


class ReachKinematics:
    """Pinocchio + CasADi evaluation of :class:`ReachState` for one robot.

    Owns its pinocchio ``Data`` (the robot's own is left alone).

    Parameters
    ----------
    robot : wbmp.robot.Robot
    """

    def __init__(self, robot):
        self.robot = robot
        self.model = robot.model
        self.data = robot.model.createData()
        self.tool_id = robot.frame_id(robot.tool_frame)
        #: indices (into all spheres) of the arm spheres, the ones the IK constrains
        self.arm_idx = np.flatnonzero(robot.arm_sphere_mask)
        frames = [str(f) for f in np.array(robot.sphere_frames)[self.arm_idx]]
        names = list(dict.fromkeys(frames))
        self._frame_ids = [robot.frame_id(f) for f in names]
        #: index (into ``_frame_ids``) of each arm sphere's frame
        self._group = np.array([names.index(f) for f in frames])
        self.local = robot.sphere_local[self.arm_idx]
        self.radii = robot.sphere_radii[self.arm_idx]
        self._self = _self_distance_function(robot)

    def tool_pose(self, q) -> np.ndarray:
        """World tool pose (4, 4) at q (9,) (in this object's own pinocchio data)."""
        return frame_pose(self.model, self.data, np.asarray(q, float), self.tool_id)

    def state(self, q) -> ReachState:
        """All of :class:`ReachState` at q (9,)."""
        q = np.asarray(q, float)
        m, d = self.model, self.data
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        world = pin.LOCAL_WORLD_ALIGNED
        tool_jac = pin.getFrameJacobian(m, d, self.tool_id, world)
        Ms = [d.oMf[f] for f in self._frame_ids]
        R = np.stack([M.rotation for M in Ms])[self._group]  # (S, 3, 3)
        t = np.stack([M.translation for M in Ms])[self._group]
        J = np.stack([pin.getFrameJacobian(m, d, f, world) for f in self._frame_ids])
        J = J[self._group]  # (S, 6, 9)
        r = np.einsum("sij,sj->si", R, self.local)  # offsets from the frame origins
        # v_point = v + ω × r  ->  J_point = J_v + J_ω × r (column by column)
        Jv, Jw = J[:, :3], J[:, 3:]
        rx, ry, rz = (r[:, i, None] for i in range(3))
        JC = np.stack(
            [
                Jv[:, 0] + Jw[:, 1] * rz - Jw[:, 2] * ry,
                Jv[:, 1] + Jw[:, 2] * rx - Jw[:, 0] * rz,
                Jv[:, 2] + Jw[:, 0] * ry - Jw[:, 1] * rx,
            ],
            axis=1,
        )
        C = r + t
        ds, dj = self._self(q)
        return ReachState(
            d.oMf[self.tool_id].homogeneous.copy(),
            tool_jac,
            C,
            JC,
            np.asarray(ds).ravel(),
            np.asarray(dj),
        )


@functools.lru_cache(maxsize=4)
def reach_kinematics(robot) -> ReachKinematics:
    """:class:`ReachKinematics` of ``robot``, built once per robot."""
    return ReachKinematics(robot)


def _self_distance_function(robot) -> ca.Function:
    """``q -> (d (P,), ∂d/∂q (P, 9))`` in one CasADi call, from the planner's cached
    kinematics (:func:`wbmp.planning.core.kin.planner_kinematics`: nothing new to build)."""
    kin = planner_kinematics(robot)
    q = ca.MX.sym("q", robot.nq)
    return ca.Function("ik_self_dist", [q], [kin.self_dist(q), kin.self_dist_jac(q)])
