"""The goal-candidate policy and the end of the pipeline, shared by wbmp and the baselines.

:func:`try_candidates` is the retry policy: up to ``max_candidates`` goal
configurations (in the order of :func:`wbmp.planning.goal.ik.iter_goal_configurations`),
several variants of the motion search for each, the first verified motion
wins, the time limit is checked before every try. :func:`finish_motion` is
the tail every planner's geometric knots go through: TOPP-RA
(:func:`wbmp.planning.timing.robust.time_parameterise_robust`: still joints
snapped, one denser retry), the sideways-slip bound, the coal verification on
the map and :func:`wbmp.planning.outputs.build_solution`. wbmp
(:mod:`wbmp.planning.planner`) and the bench's baselines
(:mod:`wbmp.bench.baselines`) call the same functions, so that the comparison is
like for like.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

from wbmp.planning import profiling
from wbmp.planning.goal.ik import iter_goal_configurations
from wbmp.planning.outputs import build_solution
from wbmp.planning.timing.robust import time_parameterise_robust
from wbmp.solution import Solution, StageTiming, Status, VerifiedMotion

log = logging.getLogger("wbmp")

#: largest integrated sideways slip of the base accepted in a timed motion, m
MAX_LATERAL_SLIP = 0.01
#: tool position tolerance of the goal configurations, m
GOAL_POS_TOL = 0.002


#: one-off costs a plan reports in ``timing_s`` outside its stages and total: the optimiser's
#: set-up (``nlp_build``, once per process and knot count) and the process's start-up
#: before its first plan (:mod:`wbmp.planning.startup`)
ONE_OFF = ("nlp_build", "process_start", "process_start_cpu")


class StageClock:
    """Wall-clock seconds per stage (summed over repeats) that also reports progress.

    Parameters
    ----------
    progress : callable(stage, fraction, info) or None
    """

    def __init__(self, progress=None):
        self.t0 = time.perf_counter()
        self.times = {}
        self.progress = progress

    def stage(self, name, info=""):
        """Context manager timing one stage ``name``."""
        if self.progress is not None:
            self.progress(name, None, info)
        return _Stage(self, name)

    def elapsed(self) -> float:
        """Seconds since the clock started."""
        return time.perf_counter() - self.t0


class _Stage:
    def __init__(self, clock, name):
        self.clock, self.name = clock, name

    def __enter__(self):
        self.prof = profiling.start(self.name)  # ``wbmp bench --profile``; off by default
        self.t = time.perf_counter()
        return self

    def __exit__(self, *exc):
        profiling.stop(self.prof)
        self.clock.times[self.name] = self.clock.times.get(self.name, 0.0) + (
            time.perf_counter() - self.t
        )
        return False


def stage_timing(clock) -> StageTiming:
    """The solution's ``timing_s`` from a :class:`StageClock` (total = time so far)."""
    t = clock.times
    extra = {"goal": t.get("goal", 0.0)}
    for key in ONE_OFF:
        if key in t:
            extra[key] = t[key]
    return StageTiming(
        map=t.get("map", 0.0),
        seed=t.get("seed", 0.0),
        optimise=t.get("optimise", 0.0),
        time_parameterise=t.get("time_parameterise", 0.0),
        verify=t.get("verify", 0.0),
        total=clock.elapsed(),
        extra=extra,
    )


def fail(problem, status, message, clock) -> Solution:
    """A failed :class:`Solution` of ``problem`` with the clock's timings (logged)."""
    log.info("%s: %s (%s)", problem.name, status, message)
    return Solution.failure(problem.name, status, message, timing=stage_timing(clock))


@dataclass(frozen=True)
class Outcome:
    """A failed try without a motion to report.

    Attributes
    ----------
    status, message : str
    next_candidate : bool
        Give up this goal candidate (its other variants cannot help, e.g. no base route).
    """

    status: str
    message: str
    next_candidate: bool = False


def goal_candidates(ctx, q_start, goal, options):
    """Lazy goal configurations (``iter_goal_configurations``) of a :class:`GoalSpec`,
    ranked as every planner tries them; ``options`` a :class:`GoalOptions`."""

    return iter_goal_configurations(
        ctx,
        q_start,
        goal.position,
        goal.rotation,
        goal.base,
        options,
        pos_tol=GOAL_POS_TOL,
        ori_tol=goal.orientation_tolerance,
    )


def try_candidates(
    problem, cands, clock, attempt, *, max_candidates: int, variants, time_limit: float
) -> Solution:
    """The first solved Solution of ``attempt`` over goal candidates × variants.

    Parameters
    ----------
    problem : wbmp.problem.Problem
    cands : iterator of goal candidates (``.q`` (9,))
    clock : StageClock
        Its ``goal`` stage gets the time spent drawing candidates.
    attempt : callable(candidate, variant) -> Solution or Outcome
        One try; a solved Solution ends the search.
    max_candidates : int
    variants : sequence
        Tried in order for each candidate (e.g. seed unfold fractions, search seeds).
    time_limit : float
        s since the clock started; checked before each try (status ``timeout``). A
        safety net, not a budget: every stage is bounded by counts (lattice
        expansions, SCP rounds, IPOPT iterations, ``max_candidates``), and a replan
        passes ``inf`` (docs/replanning.md).

    Returns
    -------
    Solution
        Solved, or the last failure's status and message.
    """
    last = (
        Status.UNREACHABLE_GOAL,
        "no collision-free goal configuration reachable from the start",
    )
    for _ in range(int(max_candidates)):
        with clock.stage("goal", "searching goal configurations"):
            cand = next(cands, None)
        if cand is None:
            break
        for variant in variants:
            if clock.elapsed() > time_limit:
                return fail(problem, Status.TIMEOUT, f"time limit of {time_limit} s reached", clock)
            out = attempt(cand, variant)
            if isinstance(out, Solution) and out.success:
                return out
            last = (out.status, out.message)
            if isinstance(out, Outcome) and out.next_candidate:
                break
    return fail(problem, last[0], last[1], clock)


def finish_motion(
    problem, robot, verifier, limits, Q, goal, clock, verify_step=0.02, qd_start=None
) -> Solution:
    """TOPP-RA, slip bound, verification and Solution for geometric knots Q (K, 9);
    ``qd_start`` (9,) or None: the motion starts at that velocity (along Q's start tangent).

    A failure is a Solution with status ``infeasible``; when the verification
    found contact its depth (m) is in ``penetration``.
    """

    with clock.stage("time_parameterise", "TOPP-RA"):
        timed = time_parameterise_robust(
            Q, limits, robot, problem.options.sample_dt, qd_start=qd_start
        )
    if not timed.ok:
        return fail(problem, Status.INFEASIBLE, f"TOPP-RA: {timed.message}", clock)
    if timed.lateral_slip_m > MAX_LATERAL_SLIP:
        msg = (
            f"the timed path slides sideways by {timed.lateral_slip_m:.3f} m "
            f"(> {MAX_LATERAL_SLIP} m)"
        )
        return fail(problem, Status.INFEASIBLE, msg, clock)
    with clock.stage("verify", "coal verification"):
        report = verifier.verify(timed.q, max_step=verify_step)
    if not report.ok:
        sol = fail(problem, Status.INFEASIBLE, f"verification failed: {report.message}", clock)
        sol.penetration = -min(report.min_clearance, report.min_clearance_self)
        return sol
    sol = build_solution(problem, robot, timed, report, goal, stage_timing(clock))
    if sol.trajectory is not None:
        # the dense samples checked, for the truth report of the same motion
        sol.verified = VerifiedMotion(sol.trajectory.q, float(verify_step), report.samples)
    return sol
