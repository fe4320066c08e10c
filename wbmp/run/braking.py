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

The bisection of each step runs on Python floats (the eight limited speeds of the two
samples round ``s``, the same IEEE operations as NumPy's on those rows, so the result
is bit for bit that of the row-wise NumPy version: tested), and the output rows are
interpolated in one vectorised pass: a stop costs about 1 ms instead of 10-20 ms.
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np


def _segment(t: list, s: float) -> tuple[int, float]:
    """Sample ``i`` and weight ``w`` in [0, 1] with ``s`` between ``t[i]`` and ``t[i + 1]``
    (``t`` a list of M >= 2 increasing times, s; clipped to the first / last segment)."""
    i = min(max(bisect_right(t, s) - 1, 0), len(t) - 2)
    w = (s - t[i]) / (t[i + 1] - t[i])
    return i, min(max(w, 0.0), 1.0)


class _Speeds:
    """The limited generalised speeds ``g`` (M, k) as Python rows, and the per-step test."""

    def __init__(self, t, g, lim):
        self.t, self.g, self.lim = t, g, lim
        self.k = range(len(lim))

    def at(self, s: float, sd: float) -> list:
        """Rows of ``g`` linearly interpolated at ``s``, times ``sd`` (k,)."""
        i, w = _segment(self.t, s)
        a, b, u = self.g[i], self.g[i + 1], 1 - w
        return [(u * a[c] + w * b[c]) * sd for c in self.k]

    def within(self, s1: float, sd1: float, g0: list) -> bool:
        """Every speed at (``s1``, ``sd1``) within its limit of ``g0`` (``|Δ| <= lim``)."""
        i, w = _segment(self.t, s1)
        a, b, u, lim = self.g[i], self.g[i + 1], 1 - w, self.lim
        for c in self.k:
            if not abs((u * a[c] + w * b[c]) * sd1 - g0[c]) <= lim[c]:
                return False
        return True


def _step(sp: _Speeds, t_end: float, s, sd, dt, iters: int = 12):
    """Next (s, ṡ): the hardest deceleration whose speed change over ``dt`` keeps every
    generalised speed within its limit (bisection on s̈ in [-ṡ/dt, 0], ``iters``
    halvings: s̈ within ṡ/dt/4096, the feasible end kept)."""
    g0 = sp.at(s, sd)

    def advance(sdd):
        sd1 = max(sd + sdd * dt, 0.0)
        s1 = min(s + 0.5 * (sd + sd1) * dt, t_end)
        return s1, sd1

    def ok(sdd):
        return sp.within(*advance(sdd), g0)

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
        The commanded motion (uniform samples ``dt`` apart, at least two).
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
    tl = t.tolist()
    sp = _Speeds(tl, g.tolist(), (amax * dt + 1e-12).tolist())
    t_end = tl[-1]
    s, sd = tl[i0], 1.0
    seg, sdots = [], []
    for _ in range(max_steps):
        seg.append(_segment(tl, s))
        sdots.append(sd)
        if sd <= 0.0 or s >= t_end:
            break
        s, sd = _step(sp, t_end, s, sd, dt)
    idx = np.array([i for i, _ in seg], int)
    wt = np.array([x for _, x in seg], float)[:, None]
    R = (1 - wt) * full[idx] + wt * full[idx + 1]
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
