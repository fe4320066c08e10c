"""Where to look from before reaching (``world.unknown: observe``, docs/observe.md).

With ``observe`` the planner drives through unseen space as if it were free, but the
arm's final approach may enter only space the robot will have observed. Before the
arm unfolds, the Kinect on the mast must have seen the *target region*: the unseen
voxels the arm sweeps unfolding from its tucked posture to the goal configuration's
at the goal's base pose (:func:`target_region`), those at most the camera's height
above the floor (above it the Kinect observes space only in front of a surface
within range, :mod:`wbmp.run.lookahead`: they are reported, not looked at).

:func:`choose_view` tries the poses of the seed's route before the arm unfolds, from
there back to the start: at each, the camera observes what the drive up to it showed
and what a turn in place towards the region (:data:`TURN_FRACTIONS` of the way) shows
(:func:`wbmp.perception.visibility.observed_from`: frustum, occlusion by the map's
known-occupied voxels, and a surface behind that returns -- a known one, or, since
where to look is a guess about what the view will find, unseen space within
:data:`~wbmp.perception.visibility.UNSEEN_BACKGROUND` behind). Of the views within
:data:`BEST_SLACK` of the best it keeps the earliest pose needing no turn (the arm only
waits for the drive to show the region), else the latest pose with the smallest turn
that keeps the clearance; none when the start pose shows :data:`COVER_MIN` of the region
against surfaces the map knows, or no view shows :data:`MIN_GAIN` more than the start.
The motion up to the view becomes a base-only prefix that the optimiser leaves as it
is -- the arm tucked, the turn kept -- and the optimiser plans the rest from the view
pose (:func:`wbmp.planning.pipeline.observe_and_optimise`), so the arm unfolds only
after the view.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbmp.perception.unseen import arm_spheres, arm_voxels
from wbmp.perception.visibility import observed_from

#: fraction of the target region (unseen, below the camera) the drive must observe for
#: no view to be added; a view is added when it observes :data:`MIN_GAIN` more of it
#: than the drive, the latest pose and smallest turn within :data:`BEST_SLACK` of the best
COVER_MIN = 0.9
MIN_GAIN = 0.2
BEST_SLACK = 0.05
#: region voxels that score the candidate views (a spread subset of a larger region)
MAX_SCORED = 400
#: arm postures from the tucked one to the goal's voxelised for the target region
REGION_STEPS = 8
#: route knots tried as the view pose, from where the arm unfolds back to the start
MAX_CANDIDATES = 16
#: fractions of the turn that faces the target region's centroid tried at a pose
TURN_FRACTIONS = (0.0, 0.5, 1.0)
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
        ``reason`` empty, none is needed: the map or the drive observes the region).
    """
    seed = np.asarray(seed, float)
    k0 = _unfold_start(seed)
    region, blind = target_region(grid, robot, q_goal, seed[k0, 3:])
    blind_m3 = float(len(blind) * grid.resolution**3)
    if not len(region):
        return ViewPlan(None, None, 0.0, region, 1.0, blind_m3)
    drive = seed[: k0 + 1] if prefix is None else np.vstack([prefix[:-1], seed[: k0 + 1]])
    c = grid.flat_centres(region)
    if len(c) > MAX_SCORED:  # a fixed spread subset scores the poses
        c = c[np.linspace(0, len(c) - 1, MAX_SCORED).astype(np.int64)]
    T0 = robot.camera_pose(drive[0])
    known = float(observed_from(grid, robot.kinect, [T0], c).mean())
    if known >= COVER_MIN:  # the start pose shows it against surfaces the map knows
        return ViewPlan(None, None, 0.0, region, known, blind_m3)
    seen = _cumulative_seen(grid, robot, drive, c)
    here = float(seen[0].mean())  # from the start pose, the estimate
    centroid = c.mean(0)
    tries = []  # (coverage, drive index, heading change)
    for i in _candidates(len(drive) - 1):
        q = drive[i]
        delta = _wrap(np.arctan2(centroid[1] - q[1], centroid[0] - q[0]) - q[2])
        tries.append((float(seen[i].mean()), i, 0.0))
        for f in TURN_FRACTIONS[1:]:
            q_look = q.copy()
            q_look[2] += f * delta
            T = robot.camera_pose(q_look)
            look = observed_from(grid, robot.kinect, [T], c, unknown_returns=True)
            tries.append((float((seen[i] | look).mean()), i, f * delta))
    best = max(t[0] for t in tries)
    if best - here < MIN_GAIN:
        why = _no_view(grid, region, here, known)
        return ViewPlan(None, None, 0.0, region, here, blind_m3, why)
    # near the best: the earliest pose without a turn (the arm waits least), else the
    # latest pose with the smallest turn
    near = [t for t in tries if t[0] >= min(best - BEST_SLACK, COVER_MIN)]
    for cov, i, turn_rad in sorted(
        near, key=lambda t: (t[2] != 0.0, t[1] * (1 - 2 * (t[2] != 0.0)), abs(t[2]))
    ):
        turn = turn_knots(drive[i], drive[i, 2] + turn_rad)
        if len(turn) > 1 and not _turn_clear(verifier, turn, clearance):
            continue
        pre = np.vstack([drive[: i + 1], turn[1:]])
        if len(pre) == 1:  # the start pose shows it
            return ViewPlan(None, None, 0.0, region, cov, blind_m3)
        return ViewPlan(pre, pre[-1].copy(), float(turn_rad), region, cov, blind_m3)
    why = "every turn in place that shows the target region comes too near the map"
    return ViewPlan(None, None, 0.0, region, here, blind_m3, why)


def _no_view(grid, region, here, known) -> str:
    """Why no view is added: no pose is estimated to show :data:`MIN_GAIN` more of the
    region than the start (``here``; ``known``: against the surfaces the map knows)."""
    return (
        f"no pose on the route before the arm unfolds is estimated to show {MIN_GAIN:.0%} "
        f"more of the {len(region) * grid.resolution**3:.3f} m³ of unseen target region "
        f"than the start ({here:.0%}; {known:.0%} against the surfaces the map knows)"
    )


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


def _candidates(last: int) -> list[int]:
    """Drive indices tried as the view pose, the latest first: knots back from the
    unfolding (index ``last`` of the drive), at most :data:`MAX_CANDIDATES`."""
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
            T = robot.camera_pose(q)
            seen[todo[observed_from(grid, robot.kinect, [T], centres[todo], True)]] = True
        out[i] = seen
    return out


def _turn_clear(verifier, turn, clearance: float) -> bool:
    """True when the turn in place ``turn`` (M, 9) keeps ``clearance`` (m) from the map
    (self-collision too), checked densely."""
    rep = verifier.verify(turn, max_step=0.02)
    return rep.min_clearance_map >= clearance and rep.min_clearance_self >= 0.0
