"""Rigid transforms and the one quaternion conversion module of wbmp.

Quaternion order per file format (and nowhere else):

* problem YAML poses ``[x, y, z, qw, qx, qy, qz]`` (cuRobo convention): **wxyz**
  -> :func:`pose_wxyz_to_matrix` / :func:`matrix_to_pose_wxyz`;
* TUM ``groundtruth.txt`` / slambook ``pose.txt`` lines ``tx ty tz qx qy qz qw``:
  **xyzw** -> :func:`pose_xyzw_to_matrix`;
* meshcat and pinocchio take rotation matrices, never quaternions here.

Internally every quaternion is ``wxyz`` (Hamilton, active rotation).
"""

from __future__ import annotations

import numpy as np


def quat_wxyz_to_matrix(q) -> np.ndarray:
    """Rotation matrix (3, 3) of a unit quaternion ``[w, x, y, z]`` (normalised here)."""
    q = np.asarray(q, dtype=float).reshape(4)
    n = np.linalg.norm(q)
    if not np.isfinite(n) or n < 1e-12:
        raise ValueError(f"quaternion {q.tolist()} has norm {n}; expected a non-zero quaternion")
    w, x, y, z = q / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quat_wxyz(R) -> np.ndarray:
    """Unit quaternion ``[w, x, y, z]`` with ``w >= 0`` of a rotation matrix (3, 3).

    Shepperd's method (numerically stable for every rotation).
    """
    R = np.asarray(R, dtype=float)
    tr = np.trace(R)
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q = np.asarray(q)
    q /= np.linalg.norm(q)
    return -q if q[0] < 0 else q


def xyzw_to_wxyz(q) -> np.ndarray:
    """Reorder ``[x, y, z, w]`` to ``[w, x, y, z]``."""
    q = np.asarray(q, dtype=float).reshape(4)
    return np.array([q[3], q[0], q[1], q[2]])


def wxyz_to_xyzw(q) -> np.ndarray:
    """Reorder ``[w, x, y, z]`` to ``[x, y, z, w]``."""
    q = np.asarray(q, dtype=float).reshape(4)
    return np.array([q[1], q[2], q[3], q[0]])


def make_transform(R=None, p=None) -> np.ndarray:
    """Homogeneous transform (4, 4) from a rotation (3, 3) and a translation (3,) in m."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = np.asarray(p, dtype=float).reshape(3)
    return T


def pose_wxyz_to_matrix(pose) -> np.ndarray:
    """Transform (4, 4) of a problem-file pose ``[x, y, z, qw, qx, qy, qz]``."""
    pose = np.asarray(pose, dtype=float).reshape(7)
    return make_transform(quat_wxyz_to_matrix(pose[3:]), pose[:3])


def matrix_to_pose_wxyz(T) -> np.ndarray:
    """Problem-file pose ``[x, y, z, qw, qx, qy, qz]`` (7,) of a transform (4, 4)."""
    T = np.asarray(T, dtype=float)
    return np.concatenate([T[:3, 3], matrix_to_quat_wxyz(T[:3, :3])])


def pose_xyzw_to_matrix(pose) -> np.ndarray:
    """Transform (4, 4) of a TUM-style pose ``[tx, ty, tz, qx, qy, qz, qw]``."""
    pose = np.asarray(pose, dtype=float).reshape(7)
    return make_transform(quat_wxyz_to_matrix(xyzw_to_wxyz(pose[3:])), pose[:3])


def rot_x(a: float) -> np.ndarray:
    """Rotation (3, 3) by ``a`` rad about x."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    """Rotation (3, 3) by ``a`` rad about y."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    """Rotation (3, 3) by ``a`` rad about z."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def planar_pose_matrix(x: float, y: float, theta: float) -> np.ndarray:
    """Transform (4, 4) of a planar base pose (eq. 2.11 with z_B = 0)."""
    return make_transform(rot_z(theta), [x, y, 0.0])


def rotation_angle(R_a, R_b) -> float:
    """Geodesic angle in rad between two rotations (3, 3)."""
    c = (np.trace(np.asarray(R_a).T @ np.asarray(R_b)) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))
