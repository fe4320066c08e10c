"""Independent check of a run: the commanded motion against the obstacles present at each time.

coal measures the exact distance between the URDF collision geometry and every
true primitive present at the sample's time (:class:`wbmp.run.true_scene.TrueScene`);
nothing here uses the map, the SDF or the optimiser's spheres.
"""

from __future__ import annotations

import numpy as np

from wbmp.planning.verify.coal_check import MotionVerifier


def true_clearances(robot, scene, t, Q, stride: int = 1, far: float = 0.5) -> np.ndarray:
    """Distance (m, capped at ``far``) from the robot at Q[i] (M, 9) to the scene at t[i] (M,).

    Samples not on the ``stride`` are NaN.
    """
    t = np.asarray(t, float)
    out = np.full(len(t), np.nan)
    empty = np.zeros((2, 2, 2), bool)
    verifiers = {}
    for i in range(0, len(t), max(int(stride), 1)):
        k = scene.epoch(t[i])
        if k not in verifiers:
            verifiers[k] = MotionVerifier(
                robot, empty, np.zeros(3), 1.0, scene.primitives(t[i]), far
            )
        ver = verifiers[k]
        if not ver.has_truth:
            out[i] = far
            continue
        G = len(ver.radius)
        _, dt, _ = ver.geometry_distances(Q[i], need_map=np.zeros(G, bool))
        out[i] = float(dt.min())
    return out


#: penetration (m) below which a sample counts as touching the true scene, not entering it
#: (the judge's stated numerical tolerance, docs/design.md §4.2)
CONTACT_TOL = 2e-4


def has_truth(scene) -> bool:
    """True when some obstacle is present at some time of the scene (the problem has primitives)."""
    return any(len(scene.primitives(t)) for t in scene.times)


def contact_warning(t, clearance) -> str | None:
    """One line saying when and how deep the motion enters the true scene, None if it never does.

    ``t`` (M,) s and ``clearance`` (M,) m as :func:`true_clearances` (NaN off stride).
    """
    t, c = np.asarray(t, float), np.asarray(clearance, float)
    bad = np.flatnonzero(np.isfinite(c) & (c < -CONTACT_TOL))
    if len(bad) == 0:
        return None
    i = bad[np.argmin(c[bad])]
    return (
        f"contact with the true scene: the motion enters an obstacle present at the time "
        f"from t = {t[bad[0]]:.2f} s to t = {t[bad[-1]]:.2f} s, "
        f"deepest {-c[i] * 1000:.0f} mm at t = {t[i]:.2f} s"
    )
