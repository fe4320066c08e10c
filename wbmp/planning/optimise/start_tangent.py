"""The optimiser's start tangent: the new path leaves the start along a moving state's velocity.

A replan that takes over at speed (:mod:`wbmp.run.replan`) starts from a state with
velocity ``q̇0`` (9,). The timing stage then starts with path speed ``ṡ0 > 0``
(:func:`wbmp.planning.timing.topp.time_parameterise`, ``qd_start``), which needs
``q̇0`` along the path's start tangent ``q'(0)``. The timing path
(:mod:`wbmp.planning.timing.path`) moves the base along its heading, ``(x, y)' =
D'(s) (cos θ, sin θ)``, with the travelled distance ``D``, the heading and the arm
joints interpolated by PCHIP through the knots; PCHIP's end slope is a formula of the
first *two* segments (Fritsch & Carlson 1980, the three-point end condition). So the
constraint holds both of them to the moving state's direction in the diff-drive's own
coordinates: for ``k = 0, 1`` the segment's arc vector

``a_k = (L_k, Δθ_k, Δq_arm,k)`` (8,), ``L_k = f_k / sinc(Δθ_k / 2)`` its signed arc
length (``f_k`` the chord along the mid heading, the non-holonomic rows make it the
whole chord)

is parallel to ``w = (v0, ω0, q̇0_arm)`` (``v0`` the forward speed) with a positive
scale: ``B a_k = 0`` (``B`` (7, 8) an orthonormal basis of ``w``'s complement) and
``ŵ · a_k >= λ_min`` (:func:`min_step`: together the two segments are at least as
long as a stop along ``ŵ`` within the acceleration limits, else the optimiser may
make them vanishingly short and turn at once, which no timing can follow from speed).
The first two segments are then one circular arc of the
curvature ``ω0 / v0`` with the arm moving in proportion, consistent with the
midpoint non-holonomic rows, and the timing path's start tangent is ``q̇0``'s
direction exactly (both PCHIP slopes are ``ŵ`` over the segments' common length
ratio). When the base does not turn (``ω0 = 0``), ``q1 - q0`` itself is parallel to
``q̇0``.

The rows and their parameters are here; :class:`wbmp.planning.optimise.nlp.CompiledNlp`
adds them when built with ``start_tangent=True`` (otherwise its problem is unchanged).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

#: segments held to the start direction (PCHIP's end slope reads the first two)
SEGMENTS = 2
#: constraint rows: per segment 7 parallel rows and one positive step
ROWS = SEGMENTS * 8
#: parameters: the basis B (7 x 8, row-major) and the unit direction ŵ (8)
PARAMS = 7 * 8 + 8
#: smallest step (m and rad, along ŵ) of each held segment: the path leaves the start
MIN_STEP = 1e-3
#: the held segments together are this many times a stop's length along ŵ (:func:`min_step`)
STOP_FACTOR = 1.2
#: a start velocity whose (v, ω, arm) norm is below this (SI) counts as rest (no constraint)
REST_SPEED = 1e-6
#: largest relative residual |B a_k| / |a_k| of an accepted solution
TOL = 1e-4


def _sinc_half(dth):
    """sin(Δθ/2) / (Δθ/2) by its Taylor series to the sixth power (error < 3e-7 for
    |Δθ| <= 1.5 rad; a knot segment turns far less), safe at Δθ = 0."""
    h2 = (0.5 * dth) ** 2
    return 1.0 - h2 / 6.0 + h2**2 / 120.0 - h2**3 / 5040.0


def arc_vector(q0, q1, lib=np):
    """The arc vector (8,) of the segment ``q0 -> q1`` (see the module docstring); ``lib``
    is numpy (arrays) or casadi (SX columns)."""
    d = q1 - q0
    thm = 0.5 * (q0[2] + q1[2])
    f = lib.cos(thm) * d[0] + lib.sin(thm) * d[1]
    L = f / _sinc_half(d[2])
    if lib is np:
        return np.concatenate([[L, d[2]], d[3:]])
    return ca.vertcat(L, d[2], d[3:])


def rows(X, p):
    """The :data:`ROWS` constraint rows (SX) of knots ``X`` (9, N) with parameters ``p``
    (:data:`PARAMS`): per held segment ``B a_k`` (7, equalities) then ``ŵ · a_k`` (>=
    :data:`MIN_STEP`)."""
    B = ca.reshape(p[:56], 8, 7).T  # row-major packing
    w = p[56:64]
    out = []
    for k in range(SEGMENTS):
        a = arc_vector(X[:, k], X[:, k + 1], lib=ca)
        out += [ca.mtimes(B, a), ca.dot(w, a)]
    return ca.vertcat(*out)


def direction(q0, qd0) -> np.ndarray | None:
    """The unit direction ŵ (8,) of a start velocity ``qd0`` (9,) at configuration ``q0``
    (9,): forward speed along the heading, yaw rate and arm speeds; None at rest."""
    q0, qd0 = np.asarray(q0, float), np.asarray(qd0, float)
    th = q0[2]
    w = np.r_[np.cos(th) * qd0[0] + np.sin(th) * qd0[1], qd0[2], qd0[3:]]
    n = float(np.linalg.norm(w))
    return None if n < REST_SPEED else w / n


def parameters(q0, qd0) -> np.ndarray:
    """The rows' parameters (:data:`PARAMS`,) for start ``q0`` (9,) and velocity ``qd0``
    (9,): an orthonormal basis of ŵ's complement (row-major) and ŵ. At rest: zeros
    (the rows are then left free by the bounds)."""
    w = direction(q0, qd0)
    if w is None:
        return np.zeros(PARAMS)
    _, _, vt = np.linalg.svd(w[None, :])
    return np.concatenate([vt[1:].ravel(), w])


def min_step(q0, qd0, limits=None) -> float:
    """Smallest step ``λ_min`` (along ŵ) of each held segment from ``q0`` at ``qd0`` (9,):
    :data:`MIN_STEP`, or half of :data:`STOP_FACTOR` times the length of a stop along ŵ
    (each of ``v``, ``ω`` and the arm joints braking at its acceleration limit of
    ``limits``, a :class:`~wbmp.robot.limits.RobotLimits`, needs ``|w| |w_j| / (2 a_j)``)
    when that is longer; :data:`MIN_STEP` without ``limits``."""
    w = direction(q0, qd0)
    if w is None or limits is None:
        return MIN_STEP
    q0, qd0 = np.asarray(q0, float), np.asarray(qd0, float)
    th = q0[2]
    speed = np.r_[np.cos(th) * qd0[0] + np.sin(th) * qd0[1], qd0[2], qd0[3:]]
    acc = np.r_[limits.base_accel, limits.base_yaw_accel, np.asarray(limits.arm_accel, float)]
    stop = float(np.linalg.norm(speed) * np.max(np.abs(speed) / (2.0 * acc)))
    return max(MIN_STEP, 0.5 * STOP_FACTOR * stop)


def bounds(on: bool, step: float = MIN_STEP) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds (:data:`ROWS`,) of the rows: held when ``on`` (each segment
    at least ``step`` along ŵ), else free."""
    if not on:
        return np.full(ROWS, -np.inf), np.full(ROWS, np.inf)
    lo, hi = np.zeros(ROWS), np.zeros(ROWS)
    lo[7::8], hi[7::8] = step, np.inf
    return lo, hi


def residual(Q, qd0) -> float:
    """Largest relative distance of the held segments' arc vectors of knots ``Q`` (N, 9)
    from the start direction of ``qd0`` (9,) (``|a_k - (ŵ·a_k) ŵ| / |a_k|``; 1 when a
    segment goes backwards or does not move); 0 at rest."""
    Q = np.asarray(Q, float)
    w = direction(Q[0], qd0)
    if w is None:
        return 0.0
    worst = 0.0
    for k in range(SEGMENTS):
        a = arc_vector(Q[k], Q[k + 1])
        along = float(w @ a)
        if along < 0.5 * MIN_STEP:
            return 1.0
        worst = max(worst, float(np.linalg.norm(a - along * w) / np.linalg.norm(a)))
    return worst
