"""The base lattice's geometry: arcs and turns in place, the analytic connection.

The motion primitives of :class:`wbmp.planning.seed.lattice.LatticeSearch` are arcs of
constant curvature of a differential drive (straights and turns in place as the limits
of zero and infinite curvature), sampled as base poses; the search ends with the
rotate-drive-rotate connection a differential drive can always make in free space
(as the analytic expansion of hybrid A*, Dolgov et al. 2008, with a differential
drive's shortest connection in place of Reeds-Shepp curves).
"""

from __future__ import annotations

import numpy as np


def arc_poses(pose, length, dtheta, n):
    """Poses (n, 3) along an arc from ``pose`` of signed ``length`` and heading change."""
    t = np.linspace(0, 1, n + 1)[1:]
    x, y, th = pose
    ths = th + dtheta * t
    if abs(dtheta) < 1e-9:
        xs, ys = x + length * t * np.cos(th), y + length * t * np.sin(th)
    else:
        r = length / dtheta
        xs = x + r * (np.sin(ths) - np.sin(th))
        ys = y - r * (np.cos(ths) - np.cos(th))
    return np.stack([xs, ys, ths], axis=1)


def rotate_drive_rotate(a, b, sample):
    """Poses from ``a`` to ``b``: turn to face b, drive straight, turn to b's heading."""
    d = b[:2] - a[:2]
    dist = float(np.hypot(*d))
    out = []
    th = a[2]
    if dist > 1e-6:
        head = np.arctan2(d[1], d[0])
        dth = np.angle(np.exp(1j * (head - th)))
        # drive backwards when that needs less turning
        if abs(dth) > np.pi / 2:
            dth = np.angle(np.exp(1j * (head + np.pi - th)))
            dist = -dist
        n = max(1, int(np.ceil(abs(dth) * 0.3 / sample)))
        out.append(arc_poses(a, 0.0, dth, n))
        th = th + dth
        n = max(1, int(np.ceil(abs(dist) / sample)))
        out.append(arc_poses(np.r_[a[:2], th], dist, 0.0, n))
    last = np.r_[b[:2], th]
    dth = np.angle(np.exp(1j * (b[2] - th)))
    n = max(1, int(np.ceil(abs(dth) * 0.3 / sample)))
    out.append(arc_poses(last, 0.0, dth, n))
    return np.concatenate(out)


def plainly_farther(pose, goal, radius: float) -> bool:
    """True when ``pose`` (3,) is plainly (by more than 1 %) farther than ``radius`` (m)
    from ``goal`` (3,) in the plane: a plain-Python test that spares the exact one."""
    dx, dy = float(goal[0] - pose[0]), float(goal[1] - pose[1])
    return dx * dx + dy * dy > (1.01 * radius) ** 2
