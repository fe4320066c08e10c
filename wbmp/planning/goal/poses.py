"""Base poses to try around a target, ranked before any IK runs."""

from __future__ import annotations

import numpy as np

from wbmp.planning.core.context import FOOTPRINT_CENTRE_X
from wbmp.planning.core.costmap import footprint_clearance

#: shoulder (arm mount) ahead of base_link, m
SHOULDER_X = 0.30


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


def candidate_poses(ctx, target_p, goal_base, opts, geo) -> np.ndarray:
    """Base poses (P, 3) to try: free footprints, ranked by route length, prior and margin.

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
    order = np.argsort(np.where(ok, cost, np.inf), kind="stable")
    return poses[order[: int(ok.sum())]]
