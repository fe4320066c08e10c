"""Stage rows A u + B x ≤ G for :mod:`wbmp.planning.timing.reachability`.

On stage i (s_i … s_{i+1}, length Δ) the parameterisation has u = s̈ constant and
x(s) = ṡ² = x_i + 2 u (s − s_i), so at the point s = s_i + f Δ:

* a speed r(s)ᵀq′(s) ṡ bounded by v:  x(s) ≤ X(s) = (v / |rᵀq′|)²; x(s) lies
  between x_i and x_{i+1}, so the stage's rows are x_i ≤ min X and
  x_{i+1} = x_i + 2 Δ u ≤ min X over its points (sufficient, hardly conservative);
* an acceleration a(s) u + b(s) x(s) bounded by ±α gives
  ±[(a + 2 f Δ b) u + b x_i] ≤ α.

:func:`limit_rows` samples every stage at ``fractions`` of its length (the end
f = 1 as the limit from inside the stage, where q″ of the C¹ path may jump; at the
ends the accelerations are toppra's "interpolation" discretisation), and bounds the
speed by its minimum over those points. :func:`toppra_rows` turns toppra
constraint objects into the same rows (for extra constraints and for comparing
the two solvers).
"""

from __future__ import annotations

import numpy as np

from wbmp.planning.timing.constraints import (
    X_CAP,
    acceleration_rows,
    velocity_bounds,
    velocity_rows,
)

#: points of every stage (fractions of its length) where the limits are imposed: both
#: ends (toppra's interpolation scheme) and the middle; the caller checks inside and
#: splits stages where a limit is still exceeded
FRACTIONS = (0.0, 0.5, 1.0)
#: accelerations (0 forward, 1 yaw, 2–7 arm) also imposed at the inner fractions: the yaw
#: acceleration θ′ s̈ + θ″ ṡ² peaks inside stages where the curvature changes; the others
#: are imposed at the ends only (each inner row costs time in every pass)
INNER_ROWS = (1,)
#: f = 1 is evaluated this fraction before the stage end (inside the stage's piece)
INSIDE = 1e-9


def path_at(spline, s):
    """q, q′, q″ at ``s`` (M,), each (M, 9)."""
    if hasattr(spline, "eval_all"):
        return spline.eval_all(s)
    return tuple(np.asarray(spline(s, k)).reshape(-1, 9) for k in range(3))


def sample_points(ss, fractions=FRACTIONS):
    """Points s_i + f Δ_i (f = 1 just inside), shape (F, N), and the stage lengths (N,)."""
    ds = np.diff(ss)
    f = np.minimum(np.asarray(fractions, dtype=float), 1.0 - INSIDE)
    return ss[None, :-1] + f[:, None] * ds[None, :], ds


def limit_rows(path, ss, limits, half_track, margin=1.0, fractions=None):
    """Rows of all robot limits sampled at ``fractions`` of every stage.

    Parameters
    ----------
    path : wbmp.planning.timing.path.GeometricPath
    ss : ndarray, shape (N+1,)
        Gridpoints.
    limits : wbmp.robot.limits.RobotLimits
    half_track : float
        l in m.
    margin : float
        Factor on every bound.
    fractions : sequence of float, optional
        Points of every stage in [0, 1] (default :data:`FRACTIONS`).

    Returns
    -------
    A, B, G : ndarray, shape (N, R)
        Two speed rows, then per fraction ± 8 acceleration rows (forward, yaw, six arm)
        at the stage ends and ± :data:`INNER_ROWS` at inner fractions.
    """
    fractions = FRACTIONS if fractions is None else fractions
    pts, ds = sample_points(ss, fractions)
    nf, n = pts.shape
    q, qs, qss = path_at(path.spline, pts.ravel())
    vmax = margin * velocity_bounds(limits)
    amax = margin * np.array([limits.base_accel, limits.base_yaw_accel, *limits.arm_accel])
    ratio = (np.abs(velocity_rows(q, qs, half_track)) / vmax).max(axis=1)
    xmax = 1.0 / np.maximum(ratio, 1.0 / np.sqrt(X_CAP)) ** 2
    # speed: x(s) is between x_i and x_{i+1} on the stage, so x_i, x_{i+1} ≤ min over the
    # stage's points is sufficient (and monotone rows keep the passes scannable)
    x_stage = xmax.reshape(nf, n).min(axis=0)
    a, b = acceleration_rows(q, qs, qss)  # (F·N, 8)
    f = np.asarray(fractions, dtype=float)  # exact f (1, not 1 − INSIDE) in the coefficients
    two_f_ds = (2.0 * f[:, None] * ds[None, :]).reshape(-1, 1)  # (F·N, 1)
    acc_u = a + two_f_ds * b
    # per fraction: ± 8 accelerations
    A = np.concatenate([acc_u, -acc_u], axis=1)
    B = np.concatenate([b, -b], axis=1)
    G = np.tile(amax, (nf * n, 2))
    # (fraction, ±, quantity) kept: all at the ends, INNER_ROWS inside
    inner = (f > 0.0) & (f < 1.0)
    keep = ~inner[:, None, None] | np.isin(np.arange(8), INNER_ROWS)[None, None, :]
    keep = np.broadcast_to(keep, (nf, 2, 8)).reshape(nf, 16)
    to_stage = lambda m: (  # noqa: E731
        m.reshape(nf, n, -1).transpose(1, 0, 2)[:, keep].reshape(n, -1)
    )
    # x_i ≤ X (A = 0, B = 1) and x_{i+1} = x_i + 2Δu ≤ X (A = 2Δ, B = 1)
    A_v = np.column_stack([np.zeros(n), 2.0 * ds])
    B_v = np.ones((n, 2))
    G_v = np.column_stack([x_stage, x_stage])
    return (
        np.hstack([A_v, to_stage(A)]),
        np.hstack([B_v, to_stage(B)]),
        np.hstack([G_v, to_stage(G)]),
    )


def toppra_rows(constraints, spline, ss):
    """Rows (N, R) of toppra canonical linear constraints, as toppra's seidel solver sees them.

    ``a u + b x + c = v, F v ≤ g`` becomes ``(F a) u + (F b) x ≤ g − F c``; ``ubound`` and
    ``xbound`` become ±u and ±x rows. The constraints' own discretisation (collocation or
    interpolation) is kept; rows of gridpoint N are dropped (K_N is the end velocity).
    """
    n = len(ss) - 1
    As, Bs, Gs = [], [], []
    for con in constraints:
        a, b, c, F, g, ubound, xbound = con.compute_constraint_params(spline, ss)
        if a is not None:
            F = np.broadcast_to(F, (n + 1, *np.shape(F)[-2:]))[:n]
            g = np.broadcast_to(g, (n + 1, np.shape(g)[-1]))[:n]
            As.append(np.einsum("ikm,im->ik", F, a[:n]))
            Bs.append(np.einsum("ikm,im->ik", F, b[:n]))
            Gs.append(g - np.einsum("ikm,im->ik", F, c[:n]))
        for bound, on_u in ((ubound, True), (xbound, False)):
            if bound is None:
                continue
            lo, hi = np.asarray(bound, float)[:n].T
            one, zero = np.ones((n, 2)) * [1.0, -1.0], np.zeros((n, 2))
            As.append(one if on_u else zero)
            Bs.append(zero if on_u else one)
            Gs.append(np.column_stack([hi, -lo]))
    return np.hstack(As), np.hstack(Bs), np.hstack(Gs)
