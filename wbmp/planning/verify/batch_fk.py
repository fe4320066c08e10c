"""Batched forward kinematics of the URDF collision geometry, and how far it moves.

The verifier needs every collision geometry's placement at hundreds of dense
samples; a pinocchio call per sample costs ~10 µs of Python overhead, whereas
composing the kinematic tree on whole (M, 3, 3) arrays costs a few µs per
joint for all samples at once (Featherstone 2008, ch. 4: ``oMi = oMparent ·
iMj · J(q)``, the same tree pinocchio walks). Results equal
``pinocchio.updateGeometryPlacements`` to round-off (tests compare them).

:func:`displacement_bound` turns consecutive placements into a certified bound
on how far any point of a geometry moved: a point ``p = t + R u`` with
``|u| <= r`` (the geometry's bounding radius about its origin) moves by at most
``|Δt| + ||ΔR||₂ r``, and ``||R₁ - R₂||₂ = 2 sin(θ/2) = sqrt(3 - tr(R₁ᵀR₂))``
for the relative rotation angle θ.
"""

from __future__ import annotations

import numpy as np

_AXES = {"X": 0, "Y": 1, "Z": 2}


def _rodrigues(axis, angle) -> np.ndarray:
    """Rotations (M, 3, 3) about unit ``axis`` (3,) by ``angle`` (M,) rad."""
    k = np.asarray(axis, float)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def _joint_kind(joint):
    """("R" | "P", axis (3,)) of a 1-DoF pinocchio joint, or None when unsupported."""
    name = joint.shortname()
    for kind in ("R", "P"):
        if name.startswith(f"JointModel{kind}") and len(name) == 12 and name[-1] in _AXES:
            axis = np.zeros(3)
            axis[_AXES[name[-1]]] = 1.0
            return kind, axis
    if name in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
        return name[10], np.asarray(joint.extract().axis, float).ravel()
    return None


class BatchKinematics:
    """Placements of every collision geometry of ``robot`` for many configurations.

    Parameters
    ----------
    robot : wbmp.robot.Robot
        Its pinocchio model must have 1-DoF joints only (revolute / prismatic,
        aligned or not), as :mod:`wbmp.robot.casadi_kin` requires.
    """

    def __init__(self, robot):
        model, gm = robot.model, robot.collision_model
        self.joints = []
        for i in range(1, model.njoints):
            kind = _joint_kind(model.joints[i])
            if kind is None or model.joints[i].nq != 1:
                raise NotImplementedError(f"joint {model.names[i]}: only 1-DoF joints supported")
            pl, iq = model.jointPlacements[i], int(model.joints[i].idx_q)
            self.joints.append((int(model.parents[i]), iq, *kind, pl.rotation, pl.translation))
        self.geoms = [
            (int(g.parentJoint), g.placement.rotation.copy(), g.placement.translation.copy())
            for g in gm.geometryObjects
        ]
        # collision spheres: (parent joint, centre in the joint frame)
        self.spheres = []
        for name, c in zip(robot.sphere_frames, np.asarray(robot.sphere_local, float), strict=True):
            f = model.frames[model.getFrameId(name)]
            self.spheres.append((int(f.parentJoint), f.placement.act(c)))

    def _chain(self, Q):
        """Lists of world rotations (M, 3, 3) and translations (M, 3) per joint (0: universe)."""
        Q = np.atleast_2d(np.asarray(Q, float))
        M = len(Q)
        Rs, ps = [np.broadcast_to(np.eye(3), (M, 3, 3))], [np.zeros((M, 3))]
        for parent, iq, kind, axis, Rpl, ppl in self.joints:
            Rp, pp = Rs[parent], ps[parent]
            base = pp + Rp @ ppl  # the joint frame's origin
            if kind == "R":
                Rs.append(Rp @ (Rpl @ _rodrigues(axis, Q[:, iq])))
                ps.append(base)
            else:
                Rs.append(Rp @ Rpl)
                ps.append(base + Q[:, iq, None] * (Rp @ (Rpl @ axis)))
        return Rs, ps

    def joint_placements(self, Q):
        """World rotations (M, J, 3, 3) and translations (M, J, 3) of the joints, J = njoints."""
        Rs, ps = self._chain(Q)
        return np.stack(Rs, axis=1), np.stack(ps, axis=1)

    def geometry_placements(self, Q):
        """World rotations (M, G, 3, 3) and origins (M, G, 3) of the collision geometries."""
        Rj, pj = self._chain(Q)
        G, M = len(self.geoms), len(pj[0])
        R = np.empty((M, G, 3, 3))
        p = np.empty((M, G, 3))
        for k, (j, Rg, pg) in enumerate(self.geoms):
            R[:, k] = Rj[j] @ Rg
            p[:, k] = Rj[j] @ pg + pj[j]
        return R, p

    def sphere_centres(self, Q, which=None) -> np.ndarray:
        """World centres (M, S, 3) of the robot's collision spheres (``robot.sphere_centres``),
        or of the spheres ``which`` (indices) only."""
        which = np.arange(len(self.spheres)) if which is None else np.asarray(which, np.int64)
        Rj, pj = self._chain(Q)
        J = np.array([self.spheres[i][0] for i in which], np.int64)
        C = np.array([self.spheres[i][1] for i in which]).reshape(-1, 3)
        out = np.empty((len(pj[0]), len(which), 3))
        for j in np.unique(J):  # the spheres of one joint in one product
            sel = np.flatnonzero(J == j)
            out[:, sel] = np.swapaxes(Rj[j] @ C[sel].T, 1, 2) + pj[j][:, None]
        return out


def displacement_bound(R, p, radius) -> np.ndarray:
    """Largest motion (M - 1, G) of any point of each geometry between consecutive samples, m.

    Parameters
    ----------
    R : (M, G, 3, 3) rotations; p : (M, G, 3) origins, m
    radius : (G,) bounding radius of each geometry about its origin, m
    """
    dt = np.linalg.norm(np.diff(p, axis=0), axis=2)
    tr = np.einsum("mgij,mgij->mg", R[1:], R[:-1])  # tr(R_{i+1}ᵀ R_i)
    return dt + np.sqrt(np.maximum(3.0 - tr, 0.0)) * np.asarray(radius, float)
