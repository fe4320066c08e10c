"""Self-collision as capsule–capsule distances, in CasADi.

The robot's own parts are capsules in the URDF (the Kinect body, a box, is
replaced by the smallest capsule along its long axis that covers it). The
clearance of a pair is the distance between the two segments minus both radii,
computed in closed form (Ericson 2005, *Real-Time Collision Detection*, §5.1.9):
exact for the URDF capsules, smooth almost everywhere, and one expression per
pair — no selection among sphere pairs.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import coal
import numpy as np

EPS = 1e-9


@dataclass(frozen=True)
class Capsule:
    """A capsule: segment ``a -> b`` (3,) in the frame of pinocchio joint ``joint``, m."""

    name: str
    joint: int
    a: np.ndarray
    b: np.ndarray
    radius: float


def _capsule_of(go) -> Capsule | None:
    """Capsule of a pinocchio GeometryObject (capsule, sphere or covering capsule of a box)."""
    g, M = go.geometry, go.placement
    if isinstance(g, coal.Capsule):
        hl, r = g.halfLength, g.radius
        a, b = np.array([0, 0, -hl]), np.array([0, 0, hl])
    elif isinstance(g, coal.Sphere):
        r, a, b = g.radius, np.zeros(3), np.zeros(3)
    elif isinstance(g, coal.Box):
        h = np.asarray(g.halfSide, float)
        ax = int(np.argmax(h))
        others = np.delete(h, ax)
        r = float(np.hypot(*others)) * 1.2
        half = max(0.0, h[ax] - np.sqrt(max(r**2 - others @ others, 0.0)))
        a, b = np.zeros(3), np.zeros(3)
        a[ax], b[ax] = -half, half
    else:
        return None
    name = go.name.removesuffix("_capsule")
    return Capsule(name, int(go.parentJoint), M.act(a), M.act(b), float(r))


def robot_capsules(robot) -> dict:
    """Capsules of the robot's collision geometry by group name (``base_box`` excluded)."""
    out = {}
    for go in robot.collision_model.geometryObjects:
        cap = _capsule_of(go)
        if cap is not None and cap.name != "base_box":
            out[cap.name] = cap
    return out


def capsule_pairs(robot) -> list:
    """(Capsule, Capsule) pairs from the model YAML's ``self_collision`` groups."""
    caps = robot_capsules(robot)
    pairs = []
    for entry in robot.spec["self_collision"]:
        for b in entry["b"]:
            if entry["a"] in caps and b in caps:
                pairs.append((caps[entry["a"]], caps[b]))
    return pairs


def _clamp01(x):
    return ca.fmin(ca.fmax(x, 0.0), 1.0)


def segment_distance(p1, q1, p2, q2, a_point: bool = False, b_point: bool = False):
    """Distance (SX) between segments p1–q1 and p2–q2 (3-vectors, SX or DM).

    ``a_point`` / ``b_point`` mark segments known to be points (zero length).
    """
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = ca.dot(d1, d1), ca.dot(d2, d2), ca.dot(d2, r)
    if a_point and b_point:
        return ca.sqrt(ca.dot(r, r) + EPS)
    if a_point:
        s, t = 0.0, _clamp01(f / e)
    elif b_point:
        s, t = _clamp01(-ca.dot(d1, r) / a), 0.0
    else:
        c, b = ca.dot(d1, r), ca.dot(d1, d2)
        denom = a * e - b * b
        s = ca.if_else(denom > EPS, _clamp01((b * f - c * e) / (denom + EPS)), 0.0)
        t = (b * s + f) / e
        s = ca.if_else(t < 0, _clamp01(-c / a), ca.if_else(t > 1, _clamp01((b - c) / a), s))
        t = _clamp01(t)
    dv = p1 + d1 * s - (p2 + d2 * t)
    return ca.sqrt(ca.dot(dv, dv) + EPS)


def capsule_clearances(robot, joint_tf, pairs):
    """Clearance expressions (SX column) of capsule pairs.

    ``joint_tf(j)`` returns the world (R, p) of pinocchio joint ``j``.
    """
    out = []
    for ca_, cb in pairs:
        Ra, pa = joint_tf(ca_.joint)
        Rb, pb = joint_tf(cb.joint)
        a0, a1 = Ra @ ca.DM(ca_.a) + pa, Ra @ ca.DM(ca_.b) + pa
        b0, b1 = Rb @ ca.DM(cb.a) + pb, Rb @ ca.DM(cb.b) + pb
        d = segment_distance(a0, a1, b0, b1, np.allclose(ca_.a, ca_.b), np.allclose(cb.a, cb.b))
        out.append(d - ca_.radius - cb.radius)
    return ca.vertcat(*out)
