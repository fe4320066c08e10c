"""Where to look from before reaching (``world.unknown: observe``, docs/observe.md).

With ``observe`` the planner drives through unseen space as if it were free, but the
arm's final approach may enter only space the robot will have observed. Before the
arm unfolds, the Kinect on the mast must have seen the *target region*: the unseen
voxels the arm sweeps unfolding from its tucked posture to the goal configuration's
at the goal's base pose (:func:`target_region`), those at most the camera's height
above the floor (above it the Kinect observes space only in front of a surface
within range, :mod:`wbmp.run.lookahead`: they are reported, not looked at).

:func:`choose_view` walks the seed's route back from where the arm starts to unfold
and takes the latest pose from which the camera, over the drive there and a turn in
place at that pose (none when the drive already shows it, else the smallest of
:data:`TURN_FRACTIONS` of the turn that faces the region), observes
:data:`COVER_MIN` of the region (:func:`wbmp.perception.visibility.observed_from`:
frustum, range and occlusion by the map's known-occupied voxels). The motion up to
the view becomes a base-only prefix that the optimiser leaves as it is -- the arm
tucked, the turn kept -- and the optimiser plans the rest from the view pose
(:func:`view_prefix`), so the arm unfolds only after the view.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbmp.perception.unseen import arm_spheres, arm_voxels
from wbmp.perception.visibility import observed_from

#: fraction of the target region (unseen, below the camera) a view must observe
COVER_MIN = 0.9
#: arm postures from the tucked one to the goal's voxelised for the target region
REGION_STEPS = 8
#: route knots tried as the view pose, from where the arm unfolds back to the start
MAX_CANDIDATES = 24
#: fractions of the turn that faces the target region tried at a pose, smallest first
TURN_FRACTIONS = (0.0, 0.25, 0.5, 0.75, 1.0)
#: heading step (rad) between the knots of the look's turn in place
TURN_STEP = 0.25


@dataclass(frozen=True)
class ViewPlan:
    """The view of the target region added before the arm unfolds.

    Attributes
    ----------
    prefix : ndarray (P, 9) or None
        The motion up to the view (the drive, then the turn in place), ending at
        ``q_view``; None when no view is needed (the map has observed the region).
    q_view : ndarray (9,) or None
        Where the camera looks from: the base pose of the view, the arm as it drove.
    turn_rad : float
        The heading change of the look's turn (0: the drive shows the region).
    region : ndarray (K,) int64
        Flat grid indices of the target region (unseen, at most the camera's height).
    covered : float
        Fraction of ``region`` the drive and the view observe.
    blind_m3 : float
        Unseen volume of the target region above the camera's height, m³.
    reason : str
        Why no view was added (empty when one was, or none was needed).
    """

    prefix: np.ndarray | None
    q_view: np.ndarray | None
    turn_rad: float
    region: np.ndarray
    covered: float
    blind_m3: float
    reason: str = ""

    @property
    def added(self) -> bool:
        """True when the motion gets a view (a prefix ending at the view pose)."""
        return self.prefix is not None


def unseen(grid, flat) -> np.ndarray:
    """Bool (K,): voxels ``flat`` (K,) no sensor has observed (log-odds between the
    free and the occupied thresholds)."""
    lo = grid.logodds.reshape(-1)[np.asarray(flat, np.int64)]
    return (lo >= grid.l_free) & (lo <= grid.l_occ)


def camera_height(robot, q) -> float:
    """Height (m) of the Kinect's optical centre at ``q`` (9,)."""
    return float(robot.camera_pose(q)[2, 3])


def target_region(grid, robot, q_goal, arm_from) -> tuple[np.ndarray, np.ndarray]:
    """``(region, blind)``: flat indices of the unseen voxels the arm sweeps unfolding
    from ``arm_from`` (6,) to ``q_goal``'s arm at ``q_goal``'s base pose, at most the
    camera's height (``region``) and above it (``blind``)."""
    mask = arm_spheres(robot)
    q = np.asarray(q_goal, float).copy()
    a0, a1 = np.asarray(arm_from, float), q[3:].copy()
    flat = []
    for s in np.linspace(0.0, 1.0, REGION_STEPS):
        q[3:] = a0 + s * (a1 - a0)
        flat.append(arm_voxels(grid, robot, q, mask))
    flat = np.unique(np.concatenate(flat))
    flat = flat[unseen(grid, flat)]
    low = grid.flat_centres(flat)[:, 2] <= camera_height(robot, q_goal)
    return flat[low], flat[~low]


def turn_knots(q, heading: float) -> np.ndarray:
    """Knots (M, 9) of a turn in place from ``q`` (9,) to ``heading`` (rad, unwrapped
    relative to ``q[2]``), every :data:`TURN_STEP` rad at most; ``q`` itself first."""
    q = np.asarray(q, float)
    if abs(heading - q[2]) < 1e-9:
        return q[None].copy()
    n = max(1, int(np.ceil(abs(heading - q[2]) / TURN_STEP)))
    out = np.repeat(q[None], n + 1, axis=0)
    out[:, 2] = np.linspace(q[2], heading, n + 1)
    return out


def _wrap(a):
    return float(np.angle(np.exp(1j * a)))


def choose_view(grid, robot, verifier, clearance, prefix, seed, q_goal) -> ViewPlan:
    """The view of the target region for the seed ``(prefix, seed)`` of
    :func:`wbmp.planning.seed.plan.plan_seed_split` towards ``q_goal`` (9,).

    Parameters
    ----------
    grid : wbmp.perception.occupancy.OccupancyGrid
        The planner's map.
    robot : wbmp.robot.Robot
    verifier : wbmp.planning.verify.coal_check.MotionVerifier
        Checks the look's turn in place (its map clearance at least ``clearance``, m).
    clearance : float
    prefix : ndarray (P, 9) or None
        The base-only part of a long drive (ends where ``seed`` starts).
    seed : ndarray (N, 9)
        The optimiser's seed; its arm holds one posture until it unfolds.
    q_goal : ndarray (9,)

    Returns
    -------
    ViewPlan
        ``prefix`` None and ``reason`` set when no view could be added (or, with
        ``reason`` empty, none is needed).
    """
    seed = np.asarray(seed, float)
    k0 = _unfold_start(seed)
    region, blind = target_region(grid, robot, q_goal, seed[k0, 3:])
    blind_m3 = float(len(blind) * grid.resolution**3)
    if not len(region):
        return ViewPlan(None, None, 0.0, region, 1.0, blind_m3)
    drive = seed[: k0 + 1] if prefix is None else np.vstack([prefix[:-1], seed[: k0 + 1]])
    offset = len(drive) - (k0 + 1)
    c = grid.flat_centres(region)
    seen = _cumulative_seen(grid, robot, drive, c)
    centroid = c.mean(0)
    best = (0.0, "")
    for i in _candidates(k0, offset):
        q = drive[i]
        face = np.arctan2(centroid[1] - q[1], centroid[0] - q[0])
        delta = _wrap(face - q[2])
        for f in TURN_FRACTIONS:
            turn = turn_knots(q, q[2] + f * delta)
            poses = [robot.camera_pose(t) for t in turn[1:]]
            now = (seen[i] | observed_from(grid, robot.kinect, poses, c)) if poses else seen[i]
            cov = float(now.mean())
            if cov > best[0]:
                best = (cov, f"at ({q[0]:.2f}, {q[1]:.2f}) m")
            if cov < COVER_MIN:
                continue
            if len(turn) > 1 and not _turn_clear(verifier, turn, clearance):
                continue
            pre = np.vstack([drive[: i + 1], turn[1:]])
            return ViewPlan(pre, pre[-1].copy(), float(f * delta), region, cov, blind_m3)
    why = (
        f"no pose on the route before the arm unfolds shows {COVER_MIN:.0%} of the "
        f"{len(region) * grid.resolution**3:.3f} m³ of unseen target region "
        f"(best {best[0]:.0%} {best[1]})"
    )
    return ViewPlan(None, None, 0.0, region, best[0], blind_m3, why)


def _unfold_start(seed) -> int:
    """Index of the last knot of ``seed`` (N, 9) before its arm starts to unfold (the arm
    there equals its posture at that knot from the first knot it held it)."""
    arm = seed[:, 3:]
    moving = np.abs(np.diff(arm, axis=0)).max(axis=1) > 1e-9
    if not moving.any():
        return len(seed) - 1
    last = np.flatnonzero(moving)
    # the last run of still knots before the final unfolding
    k = int(last[-1])
    while k > 0 and moving[k - 1]:
        k -= 1
    return k


def _candidates(k0: int, offset: int) -> list[int]:
    """Drive indices tried as the view pose, the latest first: every knot back from the
    unfolding (index ``k0 + offset`` of the drive), at most :data:`MAX_CANDIDATES`."""
    last = k0 + offset
    step = max(1, int(np.ceil((last + 1) / MAX_CANDIDATES)))
    return list(range(last, -1, -step))


def _cumulative_seen(grid, robot, drive, centres) -> np.ndarray:
    """Bool (D, K): the voxels ``centres`` (K, 3) the camera observes over the drive
    (D, 9) up to and including each of its knots."""
    out = np.zeros((len(drive), len(centres)), bool)
    seen = np.zeros(len(centres), bool)
    for i, q in enumerate(drive):
        todo = np.flatnonzero(~seen)
        if len(todo):
            seen[todo[observed_from(grid, robot.kinect, [robot.camera_pose(q)], centres[todo])]] = (
                True
            )
        out[i] = seen
    return out


def _turn_clear(verifier, turn, clearance: float) -> bool:
    """True when the turn in place ``turn`` (M, 9) keeps ``clearance`` (m) from the map
    (self-collision too), checked densely."""
    rep = verifier.verify(turn, max_step=0.02)
    return rep.min_clearance_map >= clearance and rep.min_clearance_self >= 0.0
