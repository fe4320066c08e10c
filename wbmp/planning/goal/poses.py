"""Base poses to try around a target, ranked before any IK runs."""

from __future__ import annotations

import numpy as np

from wbmp.perception.costmap import footprint_clearance
from wbmp.planning.core.context import FOOTPRINT_CENTRE_X

#: shoulder (arm mount) ahead of base_link, m
SHOULDER_X = 0.30
#: height of the shoulder (arm mount 0.44 m + column 0.29 m), m
SHOULDER_Z = 0.73
#: samples on the shoulder-to-target segment, and the part next to the target left out, m
LINE_SAMPLES = 12
LINE_END_GAP = 0.12
#: a segment passing closer than this to the map counts as blocked, m
LINE_BLOCKED = 0.02
#: extra cost of a blocked segment (m of route): tried after every unblocked pose
BLOCKED_COST = 100.0


def base_pose_candidates(target, opts) -> tuple[np.ndarray, np.ndarray]:
    """Base poses (P, 3) putting the shoulder at ``opts.shoulder_distances`` from the target.

    Rings of ``opts.n_angles`` directions, each with the headings
    ``opts.heading_offsets`` relative to facing the target. Returns the poses
    and a prior cost (P,) preferring a shoulder distance of 0.7 m and a base
    that faces the target.
    """
    rho, phi, dh = np.meshgrid(
        np.asarray(opts.shoulder_distances, float),
        2 * np.pi * np.arange(opts.n_angles) / opts.n_angles,
        np.asarray(opts.heading_offsets, float),
        indexing="ij",
    )
    rho, phi, dh = rho.ravel(), phi.ravel(), dh.ravel()
    sx, sy = target[0] - rho * np.cos(phi), target[1] - rho * np.sin(phi)
    th = phi + dh
    poses = np.stack([sx - SHOULDER_X * np.cos(th), sy - SHOULDER_X * np.sin(th), th], axis=1)
    return poses, 0.5 * np.abs(rho - 0.7) + 0.3 * np.abs(dh)


def route_lengths(ctx, geo, poses) -> np.ndarray:
    """Obstacle-aware distance (P,) from the start to each base pose's footprint centre, m."""
    poses = np.atleast_2d(poses)
    th = poses[:, 2]
    xy = poses[:, :2] + FOOTPRINT_CENTRE_X * np.stack([np.cos(th), np.sin(th)], axis=1)
    ij = ctx.costmap.cell_of(xy)
    return geo[ij[:, 0], ij[:, 1]]


def reach_line_clearance(ctx, poses, target) -> np.ndarray:
    """Smallest SDF value (P,) on the segment from each pose's shoulder to the target, m.

    A cheap proxy of whether the arm can get to the target from a base pose: a wall,
    a shelf side or a table top between shoulder and target makes the IK stall
    against it. The last ``LINE_END_GAP`` m next to the target (which may lie
    close to a surface) are left out.
    """
    poses = np.atleast_2d(poses)
    th = poses[:, 2]
    sh = np.stack(
        [
            poses[:, 0] + SHOULDER_X * np.cos(th),
            poses[:, 1] + SHOULDER_X * np.sin(th),
            np.full(len(poses), SHOULDER_Z),
        ],
        axis=1,
    )
    seg = np.asarray(target, float)[None] - sh  # (P, 3)
    length = np.linalg.norm(seg, axis=1)
    t_end = np.clip(1.0 - LINE_END_GAP / np.maximum(length, 1e-9), 0.0, 1.0)
    t = np.linspace(0.0, 1.0, LINE_SAMPLES)[None, :] * t_end[:, None]  # (P, K)
    pts = sh[:, None, :] + t[..., None] * seg[:, None, :]
    return ctx.sdf.query(pts.reshape(-1, 3)).reshape(len(poses), LINE_SAMPLES).min(axis=1)


def candidate_poses(ctx, target_p, goal_base, opts, geo) -> np.ndarray:
    """Base poses (P, 3) to try: free footprints, ranked by route length, prior and margin,
    those whose shoulder-to-target segment is blocked (:func:`reach_line_clearance`) last.

    With a required ``goal_base`` (x, y, θ or None) that pose alone (θ facing
    the target when None).
    """
    if goal_base is not None:
        x, y, th = goal_base
        if th is None:
            th = 0.0 if target_p is None else float(np.arctan2(target_p[1] - y, target_p[0] - x))
        return np.array([[x, y, th]])
    poses, prior = base_pose_candidates(target_p, opts)
    margin = footprint_clearance(ctx.costmap, ctx.robot.footprint_circles, poses)
    route = route_lengths(ctx, geo, poses)
    ok = (margin >= ctx.clearance + 0.02) & np.isfinite(route)
    cost = route + prior - np.minimum(margin, 0.3)
    cost = cost + BLOCKED_COST * (reach_line_clearance(ctx, poses, target_p) < LINE_BLOCKED)
    order = np.argsort(np.where(ok, cost, np.inf), kind="stable")
    return poses[order[: int(ok.sum())]]
