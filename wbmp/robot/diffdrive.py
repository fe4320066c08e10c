"""Differential-drive kinematics and wheel-encoder odometry of the RobuTER base.

Thesis II.2.1 (eq. 2.7–2.10). Sign convention: positive wheel speeds drive the
robot forward; the right wheel is on the robot's −y side, so a faster right
wheel turns the robot left (ω > 0), as in eq. 2.8: ω = (V_r − V_l) / (2 l).

Encoder (Table 3.4): the RobuTER incremental encoder has 500 points (lines) per
revolution. We assume it is read with x4 quadrature decoding (both edges of both
channels, thesis Fig. 3.11) and sits on the wheel axis, i.e. 2000 counts per
wheel revolution: 0.39 mm of rim travel per count for r = 0.125 m. Both are
parameters (``counts_per_rev``).
"""

from __future__ import annotations

import numpy as np

WHEEL_RADIUS = 0.125  # m, 0.25 m wheel diameter (Table 1.2)
HALF_TRACK = 0.28  # m, assumed (docs/design.md §2)
ENCODER_LINES = 500  # points per revolution (Table 3.4)
QUADRATURE = 4  # x4 decoding, assumed
COUNTS_PER_REV = ENCODER_LINES * QUADRATURE  # 2000 counts per wheel revolution


def wheels_to_twist(w_right, w_left, wheel_radius=WHEEL_RADIUS, half_track=HALF_TRACK):
    """Forward speed and yaw rate from wheel angular speeds (eq. 2.7–2.8).

    Parameters
    ----------
    w_right, w_left : float or array_like
        Right / left wheel angular speeds in rad/s.
    wheel_radius : float
        Wheel radius r in m.
    half_track : float
        Half the distance between the wheels, l, in m.

    Returns
    -------
    v : float or ndarray
        Forward speed V = r (φ̇_r + φ̇_l) / 2 in m/s.
    omega : float or ndarray
        Yaw rate ω = r (φ̇_r − φ̇_l) / (2 l) in rad/s.
    """
    vr = wheel_radius * np.asarray(w_right, dtype=float)
    vl = wheel_radius * np.asarray(w_left, dtype=float)
    return 0.5 * (vr + vl), (vr - vl) / (2.0 * half_track)


def twist_to_wheels(v, omega, wheel_radius=WHEEL_RADIUS, half_track=HALF_TRACK):
    """Wheel angular speeds from forward speed and yaw rate (inverse of eq. 2.7–2.8).

    Parameters
    ----------
    v : float or array_like
        Forward speed in m/s.
    omega : float or array_like
        Yaw rate in rad/s.
    wheel_radius, half_track : float
        r and l in m.

    Returns
    -------
    w_right, w_left : float or ndarray
        (v ± l ω) / r in rad/s.
    """
    v = np.asarray(v, dtype=float)
    omega = np.asarray(omega, dtype=float)
    return (v + half_track * omega) / wheel_radius, (v - half_track * omega) / wheel_radius


def base_commands(q, qd, wheel_radius=WHEEL_RADIUS, half_track=HALF_TRACK):
    """Base commands along a sampled trajectory (what the RobuTER driver takes).

    Parameters
    ----------
    q : array_like, shape (M, 9)
        Configurations (only θ = q[:, 2] is used).
    qd : array_like, shape (M, 9)
        Velocities (ẋ, ẏ, θ̇ used).
    wheel_radius, half_track : float
        r and l in m.

    Returns
    -------
    dict
        ``v`` (M,) forward speed cosθ ẋ + sinθ ẏ in m/s, ``omega`` (M,) yaw rate
        in rad/s, ``wheel_left`` / ``wheel_right`` (M,) wheel speeds in rad/s.
    """
    q = np.atleast_2d(np.asarray(q, dtype=float))
    qd = np.atleast_2d(np.asarray(qd, dtype=float))
    th = q[:, 2]
    v = np.cos(th) * qd[:, 0] + np.sin(th) * qd[:, 1]
    omega = qd[:, 2].copy()
    wr, wl = twist_to_wheels(v, omega, wheel_radius, half_track)
    return {"v": v, "omega": omega, "wheel_left": wl, "wheel_right": wr}


def lateral_speed(q, qd):
    """Sideways speed −sinθ ẋ + cosθ ẏ in m/s (zero for a non-holonomic base), shape (M,)."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    qd = np.atleast_2d(np.asarray(qd, dtype=float))
    return -np.sin(q[:, 2]) * qd[:, 0] + np.cos(q[:, 2]) * qd[:, 1]


def ticks_to_distance(ticks, wheel_radius=WHEEL_RADIUS, counts_per_rev=COUNTS_PER_REV):
    """Rim travel in m for encoder counts: 2π r · ticks / counts_per_rev."""
    return 2.0 * np.pi * wheel_radius * np.asarray(ticks, dtype=float) / counts_per_rev


def odometry_step(pose, d_right, d_left, half_track=HALF_TRACK):
    """One odometry update, eq. 2.9–2.10 (midpoint heading form).

    Parameters
    ----------
    pose : array_like, shape (3,)
        (x, y, θ) in m, m, rad.
    d_right, d_left : float
        Travelled distances ΔD_r, ΔD_l of the wheels in m.
    half_track : float
        l in m.

    Returns
    -------
    ndarray, shape (3,)
        Next pose ξ(k+1) = ξ(k) + [ΔD cos(θ+Δθ/2), ΔD sin(θ+Δθ/2), Δθ].
    """
    x, y, th = pose
    dd = 0.5 * (d_right + d_left)
    dth = (d_right - d_left) / (2.0 * half_track)
    mid = th + 0.5 * dth
    return np.array([x + dd * np.cos(mid), y + dd * np.sin(mid), th + dth])


def integrate_ticks(
    pose0,
    ticks_right,
    ticks_left,
    wheel_radius=WHEEL_RADIUS,
    half_track=HALF_TRACK,
    counts_per_rev=COUNTS_PER_REV,
):
    """Dead-reckoning from cumulative encoder counts (eq. 2.10 applied per sample).

    Parameters
    ----------
    pose0 : array_like, shape (3,)
        Initial pose (x, y, θ).
    ticks_right, ticks_left : array_like of int, shape (M,)
        Cumulative counts at each sample, the first being the reference
        (increments are taken between consecutive samples).
    wheel_radius, half_track : float
        r and l in m.
    counts_per_rev : int
        Counts per wheel revolution (2000 = 500 lines × 4, see module notes).

    Returns
    -------
    ndarray, shape (M, 3)
        Poses at each sample; row 0 is ``pose0``.
    """
    dr = ticks_to_distance(np.diff(np.asarray(ticks_right)), wheel_radius, counts_per_rev)
    dl = ticks_to_distance(np.diff(np.asarray(ticks_left)), wheel_radius, counts_per_rev)
    out = np.empty((len(dr) + 1, 3))
    out[0] = pose0
    for k in range(len(dr)):
        out[k + 1] = odometry_step(out[k], dr[k], dl[k], half_track)
    return out


def wheel_angles_to_ticks(phi, counts_per_rev=COUNTS_PER_REV):
    """Cumulative counts an ideal quantised encoder reads for wheel angles ``phi`` (rad).

    Counts are ``floor(phi · counts_per_rev / 2π)`` (sign-correct), as an
    incremental counter started at angle 0 reads them.
    """
    return np.floor(np.asarray(phi, dtype=float) * counts_per_rev / (2.0 * np.pi)).astype(np.int64)


def ticks_for_twist(
    v,
    omega,
    dt,
    wheel_radius=WHEEL_RADIUS,
    half_track=HALF_TRACK,
    counts_per_rev=COUNTS_PER_REV,
):
    """Cumulative counts of both wheels for a known piecewise-constant (v, ω) motion.

    Parameters
    ----------
    v, omega : array_like, shape (M,)
        Forward speed (m/s) and yaw rate (rad/s) held over each interval.
    dt : float or array_like, shape (M,)
        Interval durations in s.
    wheel_radius, half_track, counts_per_rev
        As in :func:`integrate_ticks`.

    Returns
    -------
    ticks_right, ticks_left : ndarray of int64, shape (M + 1,)
        Cumulative counts, starting at 0.
    """
    wr, wl = twist_to_wheels(v, omega, wheel_radius, half_track)
    dt = np.broadcast_to(np.asarray(dt, dtype=float), np.shape(wr))
    phi_r = np.concatenate([[0.0], np.cumsum(wr * dt)])
    phi_l = np.concatenate([[0.0], np.cumsum(wl * dt)])
    return wheel_angles_to_ticks(phi_r, counts_per_rev), wheel_angles_to_ticks(
        phi_l, counts_per_rev
    )


def arc_pose(pose, distance, dtheta):
    """Exact pose after driving a circular arc (or straight line, or turning in place).

    Parameters
    ----------
    pose : array_like, shape (3,)
        Start (x, y, θ).
    distance : float
        Signed arc length travelled by the axle midpoint, m.
    dtheta : float
        Heading change over the arc, rad.

    Returns
    -------
    ndarray, shape (3,)
        End pose. The chord has length ``distance · sinc(Δθ/2)`` and points
        along θ + Δθ/2.
    """
    x, y, th = pose
    chord = distance * np.sinc(dtheta / (2.0 * np.pi))  # np.sinc(x) = sin(πx)/(πx)
    mid = th + 0.5 * dtheta
    return np.array([x + chord * np.cos(mid), y + chord * np.sin(mid), th + dtheta])
