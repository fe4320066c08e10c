"""Exact TOPP-RA constraints for a differential-drive base plus a 6-axis arm.

toppra's canonical linear constraint (``toppra.constraint.LinearConstraint``) at
gridpoint s_i reads, with u = s̈ and x = ṡ²,

    a_i u + b_i x + c_i = v,   F v ≤ g,   xbound_i[0] ≤ x ≤ xbound_i[1].

Base quantities depend on θ(s), so per-axis boxes on ẋ, ẏ are wrong (a box
|ẋ|, |ẏ| ≤ v_max lets the forward speed reach √2 v_max on a diagonal). With
c(s) = (cos θ, sin θ) and n(s) = (−sin θ, cos θ) acting on (x, y):

* forward speed  v = cᵀ p′ ṡ,   yaw rate ω = θ′ ṡ,   rim speeds v ± l ω,
  arm speeds q′_j ṡ (and the sideways speed nᵀ p′ ṡ, ≈ 0): all of the form
  |r_iᵀ q′| ṡ ≤ v_i, i.e. an upper bound on x,
  ``xbound = [0, min_i (v_i / |r_iᵀ q′|)²]`` (first order).
* forward acceleration, from v = cᵀ ṗ:
  v̇ = cᵀ p̈ + θ̇ nᵀ ṗ = (cᵀ p′) u + (cᵀ p″ + θ′ nᵀ p′) x
  (the last term vanishes on an exactly non-holonomic path but is kept);
  yaw acceleration θ′ u + θ″ x; arm accelerations q′_j u + q″_j x:
  rows of ``a`` and ``b`` with F = [I; −I], g = [a_max; a_max] (second order).

Reference: H. Pham and Q.-C. Pham, "A New Approach to Time-Optimal Path
Parameterization Based on Reachability Analysis", IEEE T-RO 34(3), 2018.
"""

from __future__ import annotations

import numpy as np
from toppra.constraint import DiscretizationType
from toppra.constraint.linear_constraint import LinearConstraint, canlinear_colloc_to_interpolate

X_CAP = 1e6  # upper bound on ṡ² where nothing moves (keeps the LP bounded)


def _unpack(path, gridpoints):
    q = np.asarray(path(gridpoints, 0)).reshape(-1, 9)
    qs = np.asarray(path(gridpoints, 1)).reshape(-1, 9)
    return q, qs


def velocity_rows(q, qs, half_track):
    """Velocity-like quantities per unit ṡ at each gridpoint.

    Parameters
    ----------
    q, qs : ndarray, shape (N, 9)
        q(s_i) and q′(s_i).
    half_track : float
        l in m.

    Returns
    -------
    ndarray, shape (N, 11)
        Columns: forward v′ (m), yaw θ′ (rad), right rim v′ + l θ′, left rim
        v′ − l θ′ (m), arm q′_1..6 (rad), lateral nᵀp′ (m) — multiply by ṡ
        for speeds. The lateral row is 0 on a non-holonomic path; bounding it
        keeps a path that slides sideways (an optimiser failure) time-bounded.
    """
    c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
    fwd = c * qs[:, 0] + s * qs[:, 1]
    lat = -s * qs[:, 0] + c * qs[:, 1]
    yaw = qs[:, 2]
    cols = [fwd, yaw, fwd + half_track * yaw, fwd - half_track * yaw]
    return np.column_stack(cols + [qs[:, 3 + j] for j in range(6)] + [lat])


def velocity_bounds(limits):
    """Bounds (11,) matching the columns of :func:`velocity_rows`."""
    return np.array(
        [
            limits.base_speed,
            limits.base_yaw_rate,
            limits.wheel_rim_speed,
            limits.wheel_rim_speed,
            *limits.arm_speed,
            limits.base_speed,
        ]
    )


class BaseArmVelocityConstraint(LinearConstraint):
    """First-order constraint: forward speed, yaw rate, wheel rim speeds, arm speeds.

    Parameters
    ----------
    limits : wbmp.robot.limits.RobotLimits
        base_speed (m/s), base_yaw_rate (rad/s), wheel_rim_speed (m/s), arm_speed (rad/s).
    half_track : float
        l in m.
    margin : float
        Factor (≤ 1) applied to all bounds, to absorb discretisation error.
    """

    def __init__(self, limits, half_track=0.28, margin=1.0):
        super().__init__()
        self.dof = 9
        self.half_track = float(half_track)
        self.vmax = margin * velocity_bounds(limits)
        self._format_string = f"    base/wheel/arm speed limits: {self.vmax.tolist()}\n"

    def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
        """Return ``(None,)*6 + (xbound,)`` with xbound (N+1, 2) = [0, max ṡ²]."""
        q, qs = _unpack(path, gridpoints)
        ratio = np.abs(velocity_rows(q, qs, self.half_track)) / self.vmax
        worst = ratio.max(axis=1)
        xmax = 1.0 / np.maximum(worst, 1.0 / np.sqrt(X_CAP)) ** 2
        xbound = np.column_stack([np.zeros_like(xmax), xmax])
        return None, None, None, None, None, None, xbound


def acceleration_rows(q, qs, qss):
    """Coefficients (a, b) of accelerations = a u + b x at each gridpoint.

    Parameters
    ----------
    q, qs, qss : ndarray, shape (N, 9)
        q, q′, q″ at the gridpoints.

    Returns
    -------
    a, b : ndarray, shape (N, 8)
        Columns: forward acceleration (m/s²), yaw acceleration (rad/s²),
        arm accelerations q̈_1..6 (rad/s²).
    """
    c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
    fwd_a = c * qs[:, 0] + s * qs[:, 1]
    lat_s = -s * qs[:, 0] + c * qs[:, 1]
    fwd_b = c * qss[:, 0] + s * qss[:, 1] + qs[:, 2] * lat_s
    a = np.column_stack([fwd_a, qs[:, 2], qs[:, 3:]])
    b = np.column_stack([fwd_b, qss[:, 2], qss[:, 3:]])
    return a, b


class BaseArmAccelerationConstraint(LinearConstraint):
    """Second-order constraint: forward and yaw acceleration of the base, arm accelerations.

    Parameters
    ----------
    limits : wbmp.robot.limits.RobotLimits
        base_accel (m/s²), base_yaw_accel (rad/s²), arm_accel (rad/s²).
    margin : float
        Factor (≤ 1) applied to all bounds.
    discretization : toppra.constraint.DiscretizationType
        ``Interpolation`` (default, first-order accurate between gridpoints) or
        ``Collocation``.
    """

    def __init__(self, limits, margin=1.0, discretization=DiscretizationType.Interpolation):
        super().__init__()
        self.dof = 9
        self.amax = margin * np.array([limits.base_accel, limits.base_yaw_accel, *limits.arm_accel])
        self.identical = True
        self.set_discretization_type(discretization)
        self._format_string = f"    base/arm acceleration limits: {self.amax.tolist()}\n"

    def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
        """Return ``(a, b, c, F, g, None, None)`` in toppra's canonical form."""
        q, qs = _unpack(path, gridpoints)
        qss = np.asarray(path(gridpoints, 2)).reshape(-1, 9)
        a, b = acceleration_rows(q, qs, qss)
        # rows that stay (near) zero along the whole path (an arm joint that does not move:
        # below 1e-4 rad/s² per unit of s̈ or ṡ²) can never bind, and toppra's seidel
        # solver reports instances with such degenerate rows uncontrollable
        keep = (np.abs(a).max(axis=0) > 1e-4) | (np.abs(b).max(axis=0) > 1e-4)
        keep[0] = True
        a, b, amax = a[:, keep], b[:, keep], self.amax[keep]
        # a row that vanishes at a gridpoint (a joint momentarily still) also trips seidel:
        # replace it there by the forward-acceleration row rescaled to its bound (equivalent)
        zero = (np.abs(a) < 1e-12) & (np.abs(b) < 1e-12)
        if zero.any():
            scale = amax[None, :] / amax[0]
            a = np.where(zero, a[:, :1] * scale, a)
            b = np.where(zero, b[:, :1] * scale, b)
        m = a.shape[1]
        F = np.vstack([np.eye(m), -np.eye(m)])
        g = np.concatenate([amax, amax])
        c = np.zeros_like(a)
        if self.discretization_type == DiscretizationType.Collocation:
            return a, b, c, F, g, None, None
        return canlinear_colloc_to_interpolate(
            a, b, c, F, g, None, None, gridpoints, identical=True
        )
