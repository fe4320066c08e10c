"""What a run does at rest after a failed replan: counted tries before it gives up.

A failed replan brakes the robot to rest on its path, clear of the map; a robot at
rest is safe, so the run does not end there. It takes new frames at rest (later
frames from a standstill see the change better) and tries again, each try wider
than the last (:data:`TRIES`, a count, never a time):

0. ``look`` (runs with the look-ahead rule only, :mod:`wbmp.run.lookahead`): when space
   presumed occupied because no sensor observed it lies within :data:`LOOK_RADIUS` of
   the robot, turn in place to face it (:func:`wbmp.run.look.look_motion`), take the
   frames of the turn and :data:`LOOK_FRAMES_AT_REST` more, and replan: evidence
   replaces the presumption, and a presumption that blocked the way is gone if the
   space is free. Frames at rest alone face where the robot stopped, which is rarely
   where the presumed space lies;
1. ``again``: the same replan (at the tries' clearance, below) after a few new frames;
2. ``wider``: a wider base-route search (:data:`WIDE_EXPANSIONS` lattice expansions,
   :data:`WIDE_HEADINGS` headings) and more goal candidates;
3. ``back_out``: drive back along the executed path (up to :data:`BACK_OUT_M` m of it
   that the map keeps clear) and replan, wide, from there: a robot that stopped at a
   tight spot often turns where it came from;
4. ``further_goals``: goal configurations further from the first ranked (those the
   earlier tries had are skipped), wide;
5. ``wait``: wait :data:`WAIT_FRAMES` frames for a change to pass, then wide again.

Every try's motion keeps :data:`CLOSE_CLEARANCE` from the map (the problem's clearance
when less). A fused map's surfaces lie up to a voxel proud of the true ones (the
surface is taken at the face of the voxel it was seen in, and Kinect noise moves the
hit a voxel forward now and then), so a door the robot passes with centimetres to
spare in the room may leave it less than the problem's clearance in the map: the
replan at full clearance failed there, and asking it again only spends the tries.

Every try is bounded by counts as a replan is (:mod:`wbmp.planning.replan`): a wide
try's lattice searches share :data:`WIDE_REQUEST_EXPANSIONS` pops, so that one try
stays within about a second of CPU however blocked the room is. The run ends with a
status only after the last try failed; ``run.json``'s ``replans`` list holds every
try (``tried``: its name) with its status.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from dataclasses import dataclass

import numpy as np

from wbmp.planning.seed.repair import path_length, resample
from wbmp.planning.timing.robust import time_parameterise_robust
from wbmp.run.look import look_motion
from wbmp.run.replan import replan
from wbmp.run.result import ReplanRecord, replan_stages
from wbmp.run.stitch import join, make_trajectory, sample_index

log = logging.getLogger("wbmp")

#: lattice expansions of one wide search (the planner's default is 2500); the request's
#: WIDE_REQUEST_EXPANSIONS bound it further
WIDE_EXPANSIONS = 6000
#: lattice pops of all the searches of one wide try together (~0.07 ms CPU a pop at 32
#: headings; a replan's own is ``wbmp.planning.replan.REPLAN_EXPANSIONS``). Tuned on
#: problems/bench_dynamic/dyn_1_001 (the dev split's one passage closed at rest): its five
#: tries took 3.7-9 s each with the searches bounded one by one only, 1.2-1.8 s with 14 000
WIDE_REQUEST_EXPANSIONS = 8000
#: heading bins of a wide search (turns in place every 11.25°)
WIDE_HEADINGS = 32
#: goal candidates of a wide try (the planner's default is 3)
WIDE_CANDIDATES = 5
#: IK attempts of the further goals try (the goal search's default is 12; its QP steps
#: grow as much): it skips the WIDE_CANDIDATES best-ranked goals (the earlier tries') and
#: looks further
FAR_IK_ATTEMPTS = 24
#: path length (m, weighted as :func:`wbmp.planning.seed.repair.path_length`) backed out
BACK_OUT_M = 0.8
#: frames taken at rest before the wait try (at 5 Hz: 2 s)
WAIT_FRAMES = 10
#: clearance (m) of the tries' motions: less than half of the map's 5 cm voxel (a fused
#: surface lies up to a voxel proud of the true one). Tuned on the dev-seed (seed 1)
#: box_past_door rooms of ``wbmp bench --fresh --dynamic``: doors of 1.02 and 1.06 m with
#: a box 1.05-1.19 m past them, which the base (0.80 m wide) passes at an angle
CLOSE_CLEARANCE = 0.02


@dataclass(frozen=True)
class Try:
    """One recovery try.

    Attributes
    ----------
    name : str
    frames : int
        Frames taken at rest before it (the simulated time passes, the map updates).
    wide : bool
        Search with :data:`WIDE_EXPANSIONS` and :data:`WIDE_HEADINGS` (all the try's
        searches within :data:`WIDE_REQUEST_EXPANSIONS`).
    candidates : int or None
        Goal candidates (None: the planner's).
    back_out : bool
        Drive back along the executed path first.
    skip_goals : int
        Best-ranked goal configurations not tried again (``GoalOptions.skip``; the
        goal search then has :data:`FAR_IK_ATTEMPTS` IK attempts).
    clearance : float or None
        Clearance (m) of the try's motion when less than the problem's (None: the
        problem's; default :data:`CLOSE_CLEARANCE`).
    look : bool
        Turn in place to look at the presumed space near the robot first (the try is
        made only by runs with the look-ahead rule).
    """

    name: str
    frames: int = 1
    wide: bool = False
    candidates: int | None = None
    back_out: bool = False
    skip_goals: int = 0
    clearance: float | None = CLOSE_CLEARANCE
    look: bool = False

    def __post_init__(self):
        if self.clearance is not None and self.clearance < 0.0:
            raise ValueError(f"Try.clearance must be >= 0 or None, got {self.clearance}")

    def problem_for(self, problem):
        """``problem`` with this try's clearance when that is less than its own."""
        c = float(problem.options.clearance)
        if self.clearance is None or self.clearance >= c:
            return problem
        return problem.with_options(clearance=float(self.clearance))


#: radius (m) round the base within which presumed space is looked at by the look try
LOOK_RADIUS = 3.0
#: frames taken at rest after the look try's turn
LOOK_FRAMES_AT_REST = 2
#: the look try (before TRIES, in runs with the look-ahead rule)
LOOK_TRY = Try("look", frames=0, look=True)

#: the tries, in order (the run gives up after the last)
TRIES = (
    Try("again", frames=3),
    Try("wider", wide=True, candidates=WIDE_CANDIDATES),
    Try("back_out", wide=True, candidates=WIDE_CANDIDATES, back_out=True),
    Try("further_goals", wide=True, candidates=WIDE_CANDIDATES, skip_goals=WIDE_CANDIDATES),
    Try("wait", frames=WAIT_FRAMES, wide=True, candidates=WIDE_CANDIDATES),
)


def try_options(options, tr: Try):
    """The planner's ``options`` (PlannerOptions) widened as ``tr`` asks."""
    changes = {}
    if tr.wide:
        changes["seed"] = dataclasses.replace(
            options.seed,
            max_expansions=max(options.seed.max_expansions, WIDE_EXPANSIONS),
            n_headings=max(options.seed.n_headings, WIDE_HEADINGS),
            request_expansions=WIDE_REQUEST_EXPANSIONS,
        )
    goal = {}
    if tr.candidates is not None:
        changes["max_candidates"] = max(options.max_candidates, int(tr.candidates))
        goal["max_candidates"] = max(options.goal.max_candidates, int(tr.candidates))
    if tr.skip_goals:
        goal["skip"] = int(tr.skip_goals)
        more = max(options.goal.max_ik_attempts, FAR_IK_ATTEMPTS)
        goal["max_ik_attempts"] = more  # and as many more QP steps
        goal["max_ik_steps"] = options.goal.max_ik_steps * more // options.goal.max_ik_attempts
    if goal:
        changes["goal"] = dataclasses.replace(options.goal, **goal)
    return dataclasses.replace(options, **changes)


def next_frame(t: float, period: float) -> int:
    """The number of the first frame after time ``t`` (s), frames every ``period`` s."""
    return int(np.floor(t / period + 1e-9)) + 1


def frames_along(motion, t_from: float, eyes, period: float) -> int:
    """Take ``eyes``' frames of ``motion`` after time ``t_from`` (s), one every ``period``
    s up to its end; returns the number of the next frame."""
    k = next_frame(t_from, period)
    while k * period <= float(motion.t[-1]) + 1e-9:
        eyes.frame(motion, sample_index(motion, k * period), k * period, k)
        k += 1
    return k


def frames_at_rest(traj, frames: int, eyes, period: float, robot):
    """``traj`` (ending at rest) held still for ``frames`` frames, each taken by ``eyes``."""
    for _ in range(frames):
        traj = at_rest(traj, 1, period, robot)
        t = float(traj.t[-1])
        eyes.frame(traj, len(traj.t) - 1, t, int(round(t / period)))
    return traj


def at_rest(traj, frames: int, period: float, robot):
    """``traj`` (ending at rest) held still for ``frames`` sensing periods more."""
    dt = float(traj.t[1] - traj.t[0]) if len(traj.t) > 1 else 0.01
    n = int(round(frames * period / dt))
    q = np.repeat(traj.q[-1:], len(traj.t) + n, axis=0)
    q[: len(traj.t)] = traj.q
    qd = np.zeros_like(q)
    qdd = np.zeros_like(q)
    qd[: len(traj.t)], qdd[: len(traj.t)] = traj.qd, traj.qdd
    return make_trajectory(float(traj.t[0]), dt, q, qd, qdd, robot)


def back_out(traj, check, limits, robot, dt: float, length: float = BACK_OUT_M):
    """A motion (Trajectory from rest to rest) back along ``traj``'s path from its end,
    up to ``length`` m of path that keeps clear of the map (``check``:
    :class:`wbmp.run.motion_check.MotionCheck`), or None when none does."""
    Q = np.asarray(traj.q, float)[::-1]
    s = path_length(Q)
    k = int(np.searchsorted(s, length, side="right"))
    Q = Q[: max(k, 1)]
    per, _ = check.clearances(Q)
    bad = np.flatnonzero(per < 0.0)
    if bad.size:
        Q = Q[: bad[0]]
    s = path_length(Q) if len(Q) > 1 else np.zeros(1)
    if len(Q) < 2 or s[-1] < 0.1:
        return None
    knots = resample(Q, max(4, int(np.ceil(s[-1] / 0.05)) + 1))
    timed = time_parameterise_robust(knots, limits, robot, dt)
    if not timed.ok:
        return None
    qd = np.asarray(timed.qd, float).copy()
    qd[0] = qd[-1] = 0.0
    return make_trajectory(0.0, dt, timed.q, qd, timed.qdd, robot)


def tries_for(eyes) -> tuple:
    """The tries of a run whose senses are ``eyes``: :data:`LOOK_TRY` first when the run
    has the look-ahead rule."""
    return (LOOK_TRY, *TRIES) if eyes.look is not None else TRIES


def look_at_presumed(traj, eyes, period, limits, robot, clearance):
    """``(traj, note)``: ``traj`` (ending at rest) with a turn in place to face the presumed
    space near the robot and its frames, or unchanged (``note`` says why)."""
    q = traj.q[-1]
    centroid = eyes.presumed_near(q, LOOK_RADIUS)
    if centroid is None:
        return traj, ", nothing presumed near"
    dt = float(traj.t[1] - traj.t[0]) if len(traj.t) > 1 else 0.01
    i = len(traj.t) - 1
    looked = look_motion(traj, i, centroid, eyes.check, eyes.unseen, limits, dt, robot, clearance)
    if looked is None:
        return traj, ", no clear turn to look"
    frames_along(looked, float(traj.t[-1]), eyes, period)
    traj = frames_at_rest(looked, LOOK_FRAMES_AT_REST, eyes, period, robot)
    return traj, f", turned to {float(traj.q[-1, 2]):+.2f} rad"


def recover(planner, problem, current, old, h, traj, eyes, period, limits, clearance=-0.025):
    """The counted tries at rest after a failed replan (:func:`tries_for`).

    ``old``: the motion that was being replaced (its rest from sample ``h`` is the warm
    seed), ``traj``: the stitched motion so far, ending at rest; ``eyes``: the run's
    senses (frames, the check, the index, the result); ``clearance`` (m): what a look's
    turn keeps from the map. Returns ``(traj, new)``: the stitched motion (with the time
    waited at rest, any look or back-out and ``new``'s motion when it succeeded) and the
    last try's Solution.
    """
    robot, result = planner.robot_for(problem), eyes.result
    dt = float(problem.options.sample_dt)
    tries = tries_for(eyes)
    new = None
    for n, tr in enumerate(tries, 1):
        traj = frames_at_rest(traj, tr.frames, eyes, period, robot)
        note = ""
        if tr.look:
            traj, note = look_at_presumed(traj, eyes, period, limits, robot, clearance)
        t0 = eyes.t0  # the latency of a try: from its last frame's fusion on
        if tr.back_out:
            back = back_out(traj, eyes.check, limits, robot, dt)
            if back is not None:
                traj = join(traj, len(traj.t) - 1, back, robot)
                note = f", backed out {back.duration:.1f} s along the executed path"
        new = replan(
            planner,
            dataclasses.replace(current, trajectory=old),
            eyes.check.world,
            float(old.t[h]),
            traj.q[-1],
            np.zeros(9),
            problem=tr.problem_for(problem),
            index=eyes.index,
            options=try_options(planner.options, tr),
        )
        lat = time.perf_counter() - t0
        why = f"recovery try {n}/{len(tries)} at rest: {tr.name}{note}"
        log.info("t = %.2f s: %s: %s", traj.t[-1], why, new.status)
        stages = replan_stages(new, **result.timings[-1], latency_s=lat)
        act = "taken" if new.success else "failed"
        result.replans.append(
            ReplanRecord(traj.t[-1], why, lat, new.status, new, stages, act, tr.name)
        )
        if new.success:
            return join(traj, len(traj.t) - 1, new.trajectory, robot), new
    return traj, new
