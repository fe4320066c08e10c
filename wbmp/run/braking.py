"""Stop along the current path within the acceleration limits (a time scaling of the path).

The commanded motion ``q(s)`` (old time ``s``) is replayed with a new clock ``τ``:
``q̃(τ) = q(s(τ))``, ``q̃' = q'(s) ṡ``, ``q̃'' = q''(s) ṡ² + q'(s) s̈``, starting
with ``ṡ = 1`` (position and velocity continuous) and decreasing ``ṡ`` to 0 as fast
as the limits allow. The same holds for the base's forward speed ``v`` and yaw rate
``ω`` (the path is the same, so the base stays nonholonomic). Each step picks the
most negative ``s̈`` whose speed change over the sample period stays within
``a_max`` for the arm joints, ``v`` and ``ω`` (checked on the samples themselves, so
finite differences of the output obey the limits); ``s̈ = 0`` replays the old motion,
which obeyed them, so speeds only fall and stay within their limits.
"""

from __future__ import annotations

import numpy as np


def _interp(t, arr, s):
    """Rows of ``arr`` (M, k) linearly interpolated at time ``s``."""
    i = int(np.clip(np.searchsorted(t, s, side="right") - 1, 0, len(t) - 2))
    w = float(np.clip((s - t[i]) / (t[i + 1] - t[i]), 0.0, 1.0))
    return (1 - w) * arr[i] + w * arr[i + 1]


def _step(t, g, amax, s, sd, dt, iters: int = 12):
    """Next (s, ṡ): the hardest deceleration whose speed change over ``dt`` keeps every
    generalised speed (rows of ``g``) within ``amax`` (bisection on s̈ in [-ṡ/dt, 0],
    ``iters`` halvings: s̈ within ṡ/dt/4096, the feasible end kept)."""
    g0 = _interp(t, g, s) * sd

    def advance(sdd):
        sd1 = max(sd + sdd * dt, 0.0)
        s1 = min(s + 0.5 * (sd + sd1) * dt, float(t[-1]))
        return s1, sd1

    def ok(sdd):
        s1, sd1 = advance(sdd)
        return bool(np.all(np.abs(_interp(t, g, s1) * sd1 - g0) <= amax * dt + 1e-12))

    lo, hi = -sd / dt, 0.0
    if ok(lo):
        return advance(lo)
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return advance(hi)


def brake_along(traj, i0: int, limits, dt: float, max_steps: int = 100_000):
    """Samples of a stop along ``traj`` starting at its sample ``i0``.

    Parameters
    ----------
    traj : wbmp.solution.Trajectory
        The commanded motion (uniform samples ``dt`` apart).
    i0 : int
        Sample where braking begins (its q and q̇ are kept).
    limits : wbmp.robot.limits.RobotLimits
        Uses ``base_accel``, ``base_yaw_accel`` and ``arm_accel``.
    dt : float
        Sample period of the output, s.

    Returns
    -------
    dict
        ``q, qd, qdd`` (K, 9) and ``v, omega, sdot`` (K,), first row at ``traj`` sample
        ``i0``, last row at rest.
    """
    t = np.asarray(traj.t, float)
    cmd = traj.base_cmd
    v, w = np.asarray(cmd.v, float), np.asarray(cmd.omega, float)
    # generalised speeds whose accelerations are limited: v, ω, six arm joints
    g = np.column_stack([v, w, traj.qd[:, 3:]])
    amax = np.array([limits.base_accel, limits.base_yaw_accel, *limits.arm_accel], float)
    full = np.column_stack([traj.q, traj.qd, traj.qdd, v, w])
    s, sd = float(t[i0]), 1.0
    rows, sdots = [], []
    for _ in range(max_steps):
        rows.append(_interp(t, full, s))
        sdots.append(sd)
        if sd <= 0.0 or s >= t[-1]:
            break
        s, sd = _step(t, g, amax, s, sd, dt)
    R = np.array(rows)
    sdot = np.array(sdots)
    q, qd_old = R[:, :9], R[:, 9:18]
    qd = qd_old * sdot[:, None]
    qdd = np.gradient(qd, dt, axis=0) if len(qd) > 1 else np.zeros_like(qd)
    qdd[-1] = 0.0
    return {
        "q": q,
        "qd": qd,
        "qdd": qdd,
        "v": R[:, 27] * sdot,
        "omega": R[:, 28] * sdot,
        "sdot": sdot,
    }
