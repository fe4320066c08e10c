"""CasADi forward kinematics generated from a pinocchio model.

The PyPI ``pin`` wheel has no ``pinocchio.casadi``; this module walks
``model.jointPlacements`` and each joint's axis to build the same kinematic
tree in CasADi SX (Featherstone 2008, ch. 4: ``oMi = oMparent · iMj · J(q)``).
The functions are SX-callable, so an optimiser can embed them symbolically.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import pinocchio as pin


def _rot_axis(axis: np.ndarray, angle):
    """Rodrigues rotation (3x3 SX) about unit ``axis`` (3,) by ``angle``."""
    k = ca.DM(axis)
    kx = ca.skew(k)
    return ca.DM.eye(3) + ca.sin(angle) * kx + (1 - ca.cos(angle)) * (kx @ kx)


_AXES = {"X": np.array([1.0, 0, 0]), "Y": np.array([0, 1.0, 0]), "Z": np.array([0, 0, 1.0])}


def _joint_motion(joint, qi):
    """(R, p) of a 1-DoF joint's motion for coordinate ``qi`` (SX)."""
    name = joint.shortname()
    if name.startswith("JointModelR") and name[-1] in _AXES and len(name) == 12:
        return _rot_axis(_AXES[name[-1]], qi), ca.DM.zeros(3)
    if name.startswith("JointModelP") and name[-1] in _AXES and len(name) == 12:
        return ca.DM.eye(3), ca.DM(_AXES[name[-1]]) * qi
    if name == "JointModelRevoluteUnaligned":
        return _rot_axis(np.asarray(joint.extract().axis).ravel(), qi), ca.DM.zeros(3)
    if name == "JointModelPrismaticUnaligned":
        return ca.DM.eye(3), ca.DM(np.asarray(joint.extract().axis).ravel()) * qi
    raise NotImplementedError(f"joint type {name} is not supported by the CasADi kinematics")


def _compose(a, b):
    """Compose transforms given as (R, p) pairs: a · b."""
    return a[0] @ b[0], a[0] @ b[1] + a[1]


def _se3(m: pin.SE3):
    return ca.DM(m.rotation), ca.DM(m.translation)


def frame_transforms(model: pin.Model, q) -> list:
    """World (R, p) of every pinocchio frame of ``model`` at symbolic ``q`` (nq,)."""
    joints = [(ca.DM.eye(3), ca.DM.zeros(3))]
    for i in range(1, model.njoints):
        jm = model.joints[i]
        if jm.nq != 1:
            raise NotImplementedError("only 1-DoF joints are supported")
        local = _compose(_se3(model.jointPlacements[i]), _joint_motion(jm, q[jm.idx_q]))
        joints.append(_compose(joints[model.parents[i]], local))
    return [_compose(joints[f.parentJoint], _se3(f.placement)) for f in model.frames]


@dataclass(frozen=True)
class CasadiKinematics:
    """CasADi functions of the configuration q (9,).

    Attributes
    ----------
    tool_pose : casadi.Function
        ``q -> T`` (4x4), world pose of the tool frame.
    sphere_centres : casadi.Function
        ``q -> C`` (S x 3), world centres of the collision spheres, m.
    base_sphere_local : casadi.Function
        ``q -> C`` (S x 3), the same centres expressed in ``base_link``.
    frame_pose : dict of str -> casadi.Function
        ``q -> T`` (4x4) for the named frames it was built with.
    """

    tool_pose: ca.Function
    sphere_centres: ca.Function
    base_sphere_local: ca.Function
    frame_pose: dict


def build_casadi_kinematics(model, tool_frame, sphere_frames, sphere_local, extra_frames=()):
    """Build :class:`CasadiKinematics` for a pinocchio model.

    Parameters
    ----------
    model : pinocchio.Model
        Kinematic model with 1-DoF joints only (nq = nv).
    tool_frame : str
        Name of the tool frame.
    sphere_frames : sequence of str, length S
        Frame carrying each sphere.
    sphere_local : array (S, 3)
        Sphere centres in their frames, m.
    extra_frames : sequence of str
        More frames to expose in ``frame_pose``.
    """
    q = ca.SX.sym("q", model.nq)
    tf = frame_transforms(model, q)
    fid = {f.name: i for i, f in enumerate(model.frames)}

    def pose_fn(name):
        R, p = tf[fid[name]]
        T = ca.vertcat(ca.horzcat(R, p), ca.DM([[0, 0, 0, 1]]))
        return ca.Function(f"pose_{name}", [q], [T], ["q"], ["T"])

    rows, rows_b = [], []
    Rb, pb = tf[fid["base_link"]]
    for frame, c in zip(sphere_frames, np.asarray(sphere_local, float), strict=True):
        R, p = tf[fid[frame]]
        w = R @ ca.DM(c) + p
        rows.append(w.T)
        rows_b.append((Rb.T @ (w - pb)).T)
    centres = ca.Function("sphere_centres", [q], [ca.vertcat(*rows)], ["q"], ["C"])
    local = ca.Function("base_sphere_local", [q], [ca.vertcat(*rows_b)], ["q"], ["C"])
    frames = {n: pose_fn(n) for n in {tool_frame, "base_link", *extra_frames}}
    return CasadiKinematics(frames[tool_frame], centres, local, frames)
