"""The RobuTER ultrasonic ring (thesis Tables 3.2/3.3, Fig. 3.9).

A sensor at ``(x, y, z, yaw)`` in ``base_link`` has polar mount parameters
``r = hypot(x, y)``, ``gamma = atan2(y, x)``, ``beta = yaw``. A range reading
``d`` from a base at world pose ``(X, Y, alpha)`` lands at

    X_s = X + r cos(gamma + alpha) + d cos(beta + alpha)
    Y_s = Y + r sin(gamma + alpha) + d sin(beta + alpha)

at the sensor height z. Readings at or beyond ``max_range`` are "no echo": they
clear their beam up to ``max_range`` and insert no hit. Each reading is one
ray along the beam axis (the beam's cone is not spread in the map).
"""

from __future__ import annotations

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.primitives import ray_cast


def _check(sonars) -> np.ndarray:
    s = np.asarray(sonars, float)
    if s.ndim != 2 or s.shape[1] != 4:
        raise InputError(f"sonar table must be (S, 4) [x, y, z, yaw], got shape {s.shape}")
    return s


def sonar_origins(base_pose, sonars) -> np.ndarray:
    """World positions (S, 3) m of the sensors for a base pose (X, Y, alpha)."""
    s = _check(sonars)
    X, Y, a = (float(v) for v in base_pose)
    r, gamma = np.hypot(s[:, 0], s[:, 1]), np.arctan2(s[:, 1], s[:, 0])
    return np.stack([X + r * np.cos(gamma + a), Y + r * np.sin(gamma + a), s[:, 2]], axis=1)


def sonar_points(base_pose, sonars, ranges) -> np.ndarray:
    """World points (S, 3) m of range readings ``ranges`` (S,) m (Fig. 3.9 projection)."""
    s = _check(sonars)
    d = np.asarray(ranges, float).reshape(len(s))
    beta = s[:, 3] + float(base_pose[2])
    o = sonar_origins(base_pose, s)
    return o + np.stack([d * np.cos(beta), d * np.sin(beta), np.zeros_like(d)], axis=1)


def simulate_sonar(prims, base_pose, sonars, max_range: float = 3.0) -> np.ndarray:
    """Ranges (S,) m each sensor reads of the primitives (``max_range`` when nothing is hit)."""
    s = _check(sonars)
    o = sonar_origins(base_pose, s)
    beta = s[:, 3] + float(base_pose[2])
    dirs = np.stack([np.cos(beta), np.sin(beta), np.zeros_like(beta)], axis=1)
    out = np.full(len(s), float(max_range))
    for k in range(len(s)):
        t = ray_cast(prims, o[k], dirs[k : k + 1])[0]
        out[k] = min(t, max_range)
    return out


def integrate_sonar(grid, base_pose, sonars, ranges, max_range: float = 3.0) -> None:
    """Insert a ring of readings into an OccupancyGrid (hits and free beams)."""
    d = np.asarray(ranges, float)
    hit = d < max_range
    ends = sonar_points(base_pose, sonars, np.minimum(d, max_range))
    grid.integrate_rays(sonar_origins(base_pose, sonars), ends, hit=hit)
