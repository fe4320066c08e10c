"""Floor-plane fitting and the level world frame for real Kinect data.

Real trajectories (slambook2's Kinect room) live in a world frame that is not
level. :func:`level_transform` maps a floor plane ``n . x + d = 0`` to ``z = 0``
with ``z`` up (towards the cameras), ``x`` along the mean camera heading
projected on the floor. :func:`fit_plane_ransac` finds the floor in the data
(RANSAC restricted to planes within ``max_angle`` of an "up" hint such as the
cameras' -y axis, PCL's perpendicular-plane model), refined by least squares on
the inliers.

Run ``python -m wbmp.perception.align problems/data/kinect_room`` to rewrite
``poses_level.txt`` there.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.camera import SLAMBOOK_INTRINSICS, backproject
from wbmp.perception.io import read_depth, read_pose_list, write_pose_list


def fit_plane_ransac(points, threshold=0.02, iters=300, seed=0, normal_hint=None, max_angle=0.5):
    """Dominant plane of points (N, 3) m by RANSAC.

    Parameters
    ----------
    threshold : float
        Inlier distance, m.
    iters : int
        Number of 3-point hypotheses.
    seed : int
    normal_hint : (3,) array, optional
        Only planes whose normal is within ``max_angle`` rad of +-hint are kept.

    Returns
    -------
    n : (3,) unit normal (oriented along ``normal_hint`` when given)
    d : float, so that ``n . x + d = 0`` on the plane
    inliers : (N,) bool
    """
    P = np.asarray(points, float).reshape(-1, 3)
    if len(P) < 3:
        raise InputError(f"need at least 3 points to fit a plane, got {len(P)}")
    rng = np.random.default_rng(seed)
    sample = P if len(P) <= 20000 else P[rng.choice(len(P), 20000, replace=False)]
    tri = sample[rng.integers(0, len(sample), size=(iters, 3))]
    nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    ln = np.linalg.norm(nrm, axis=1)
    ok = ln > 1e-9
    nrm, tri = nrm[ok] / ln[ok, None], tri[ok]
    if normal_hint is not None:
        h = np.asarray(normal_hint, float) / np.linalg.norm(normal_hint)
        keep = np.abs(nrm @ h) >= np.cos(max_angle)
        nrm, tri = nrm[keep], tri[keep]
    if len(nrm) == 0:
        raise InputError("RANSAC found no plane hypothesis matching the normal hint")
    dd = -np.sum(nrm * tri[:, 0], axis=1)
    scores = (np.abs(sample @ nrm.T + dd) < threshold).sum(axis=0)
    best = int(np.argmax(scores))
    n, d = nrm[best], dd[best]
    for _ in range(3):  # least-squares refinement on inliers
        inl = np.abs(P @ n + d) < threshold
        c = P[inl].mean(axis=0)
        n = np.linalg.svd(P[inl] - c, full_matrices=False)[2][-1]
        d = -float(n @ c)
    if normal_hint is not None and n @ normal_hint < 0:
        n, d = -n, -d
    return n, float(d), np.abs(P @ n + d) < threshold


def level_transform(n, d, up_point=None, heading=None) -> np.ndarray:
    """Transform (4, 4) from the data's world frame to a level frame with the plane at z = 0.

    Parameters
    ----------
    n : (3,) plane normal, d : float (``n . x + d = 0``)
    up_point : (3,) array, optional
        A point that must end above the floor (e.g. a camera centre); flips n if needed.
    heading : (3,) array, optional
        Direction that becomes +x after projection on the floor (default: the
        data's x axis projected).
    """
    n = np.asarray(n, float)
    s = np.linalg.norm(n)
    n, d = n / s, float(d) / s
    if up_point is not None and n @ up_point + d < 0:
        n, d = -n, -d
    h = np.array([1.0, 0, 0]) if heading is None else np.asarray(heading, float)
    x = h - (h @ n) * n
    if np.linalg.norm(x) < 1e-6:
        x = np.array([0, 1.0, 0]) - n[1] * n
    x /= np.linalg.norm(x)
    y = np.cross(n, x)
    T = np.eye(4)
    T[:3, :3] = np.stack([x, y, n])
    T[:3, 3] = [0.0, 0.0, d]
    return T


def level_frame_from_frames(depths, poses, intr, margin=0.5, floor_threshold=0.03):
    """Level transform for posed depth frames: RANSAC floor fit, z up, positive x/y.

    Parameters
    ----------
    depths : sequence of (H, W) depth arrays, m
    poses : (N, 4, 4) camera-to-world
    intr : KinectIntrinsics
    margin : float
        x/y offset, m, so that the cameras and the fused cloud's 1st percentile
        lie at or above ``margin``.

    Returns
    -------
    T_level_world : (4, 4)
    plane : (n (3,), d) in the data's world frame (n pointing up)
    """

    poses = np.asarray(poses, float)
    cloud = np.vstack([backproject(d, intr, T) for d, T in zip(depths, poses, strict=True)])
    up = -poses[:, :3, 1].mean(axis=0)  # optical y points down
    n, d, _ = fit_plane_ransac(cloud, threshold=floor_threshold, normal_hint=up)
    T = level_transform(n, d, up_point=poses[0, :3, 3], heading=poses[:, :3, 2].mean(axis=0))
    lv = cloud @ T[:3, :3].T + T[:3, 3]
    cams = (T @ poses)[:, :2, 3]
    T[:2, 3] += margin - np.minimum(np.percentile(lv[:, :2], 1, axis=0), cams.min(axis=0))
    return T, (n, d)


def _main(folder) -> int:
    folder = Path(folder)
    poses, _ = read_pose_list(folder / "pose.txt")
    depths = [read_depth(folder / "depth" / f"{i + 1}.pgm") for i in range(len(poses))]
    T, (n, d) = level_frame_from_frames(depths, poses, SLAMBOOK_INTRINSICS)
    write_pose_list(folder / "poses_level.txt", T @ poses)
    sys.stdout.write(f"floor n = {np.round(n, 4).tolist()}, d = {d:.4f}\n")
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1] if len(sys.argv) > 1 else "problems/data/kinect_room"))
