"""Where an IK search starts: wrist angles for an oriented target, a pre-reach point
for a target under a board.

Both only shape the start of the local search of :mod:`wbmp.planning.goal.ik`
(a damped least-squares QP iteration finds the nearest local solution): from
the ready wrist an oriented reach often stalls with a wrist joint at its limit,
and a tool coming down towards a target in a shelf compartment stalls on the
board above it. Measured on ``wbmp bench problems/bench``: with both, the first
base pose tried gives a goal configuration on all 30 problems (before: 25).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wbmp.planning.goal.poses import SHOULDER_X


def wrist_seed(kin, q0, target_R) -> np.ndarray:
    """Wrist angles (q4, q5, q6) (3,) from :data:`WRIST_SEEDS` whose tool orientation at
    ``q0`` (9,) is nearest ``target_R``: the IK then starts on the right side of the
    wrist's joint limits instead of stalling against them."""
    best, out = np.inf, q0[6:]
    q = q0.copy()
    for w in WRIST_SEEDS:
        q[6:] = w
        R = kin.tool_pose(q)[:3, :3]
        err = np.linalg.norm(pin.log3(target_R @ R.T))
        if err < best:
            best, out = err, w
    return np.array(out, float)


#: wrist starting angles tried for an oriented target (rad)
WRIST_SEEDS = [
    (a, b, c) for a in (-0.8, 0.0, 0.8, 1.55) for b in (-1.0, -0.4, 0.3) for c in (-1.5, 0.0, 1.5)
]


def pre_reach_point(ctx, pose, target_p, target_R=None):
    """The point (3,) in front of a target under a board (a shelf compartment), else None.

    A target counts as covered when the SDF comes within ``COVER_DIST`` of the
    vertical segment up to ``COVER_HEIGHT`` above it. The point lies ``VIA_BACK`` m
    back along the tool's approach axis (z) for an oriented target, else
    horizontally towards the base's shoulder.
    """
    p = np.asarray(target_p, float)
    up = p[None] + np.linspace(0.08, COVER_HEIGHT, 5)[:, None] * np.array([0.0, 0.0, 1.0])
    if ctx.sdf.query(up).min() >= COVER_DIST:
        return None
    if target_R is not None:
        a = np.asarray(target_R, float)[:, 2]
    else:
        th = pose[2]
        sh = np.array([pose[0] + SHOULDER_X * np.cos(th), pose[1] + SHOULDER_X * np.sin(th), p[2]])
        a = p - sh
        a[2] = 0.0
    n = np.linalg.norm(a)
    return None if n < 1e-9 else p - VIA_BACK * a / n


#: pre-reach: how far back from the target, the tolerance of reaching it (m), and what
#: counts as a board over the target (m)
VIA_BACK = 0.25
VIA_TOL = 0.03
COVER_HEIGHT = 0.35
COVER_DIST = 0.06
