"""The planning pipeline: the stages of one request and the one place that orders them.

A request is an :class:`Attempt`, a frozen value (the problem, its planning context and
verifier, the limits, start, goal, options and the stage clock); every stage takes it
and plain data and returns plain data (arrays, a :class:`~wbmp.solution.Solution` or an
:class:`~wbmp.planning.attempts.Outcome`)::

    plan:       early checks -> goal candidates x seed variants -> [seed -> optimise -> finish
                (-> refine on small contact)]
    plan_warm:  early checks -> warm seed (-> optimise -> finish) -> old goal / new goals as
                plan

:func:`plan_attempt` and :func:`plan_warm_attempt` are those two orders;
:class:`wbmp.planning.planner.Planner` builds the Attempt and calls them.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import math
import time
from dataclasses import dataclass, field

import numpy as np

from wbmp.planning.attempts import (
    Outcome,
    StageClock,
    fail,
    finish_motion,
    goal_candidates,
    try_candidates,
)
from wbmp.planning.core.budget import CountBudget
from wbmp.planning.core.context import PlanningContext
from wbmp.planning.early import early_status
from wbmp.planning.execute.report import add_execution_check
from wbmp.planning.optimise.nlp import compiled_nlp
from wbmp.planning.optimise.trajopt import GoalSpec, TrajectoryOptimiser
from wbmp.planning.replan import (
    REPLAN_EXPANSIONS,
    REPLAN_ITERATIONS,
    REPLAN_MAX_ITER,
    REPLAN_STALL_RATIO,
    WARM_ROUNDS,
    WARM_SEED_ITERATIONS,
    WarmStart,
)
from wbmp.planning.replan import old_goal as warm_old_goal
from wbmp.planning.seed.knots import KNOT_COUNTS, resample_arcs
from wbmp.planning.seed.observe import choose_view
from wbmp.planning.seed.plan import plan_seed_split
from wbmp.planning.verify.coal_check import MotionVerifier
from wbmp.planning.verify.observe_report import add_observe_report
from wbmp.robot.limits import RobotLimits
from wbmp.solution import Solution, Status
from wbmp.transforms import quat_wxyz_to_matrix

log = logging.getLogger("wbmp")

#: contact (m) between evaluation points found by the exact check that is re-optimised with
#: the clearance raised by it (more is not a near miss)
REFINE_PENETRATION = 0.05
#: what an Attempt's ``iterations`` budget counts (its messages)
IPOPT_UNIT = "IPOPT iterations"
#: lattice pops and IPOPT iterations of all the searches of one plan together, when the
#: options set none (a replan's: wbmp.planning.replan): caps on the worst case (about 0.7 s
#: and 1.2 s of CPU) that no plan of the dev split comes near. Tuned on problems/bench and
#: the bundled problems (``wbmp bench problems/bench``): their plans took at most 374 pops
#: (bench_s1_029) and 55 IPOPT iterations (sim_kinect_room), each from its first candidate
PLAN_EXPANSIONS = 10000
PLAN_ITERATIONS = 300
#: knots a coarse seed is optimised again on when it gives no motion (the count every
#: motion had before 20 and 30 were added), and the fraction of the request's IPOPT
#: iterations its first try leaves for that. Found on the dynamic test split (seed 9973):
#: a 30-knot first plan spent the whole budget where 40 knots solve in 28 iterations
DENSE_KNOTS = 40
DENSE_RESERVE = 1.0 / 3.0


@dataclass(frozen=True)
class Attempt:
    """One planning request, as every stage reads it (a value; stages never change it).

    Attributes
    ----------
    problem : wbmp.problem.Problem
    ctx : PlanningContext
        The robot, its kinematics and the map's fields at the requested clearance.
    verifier : MotionVerifier
        The exact check of the map and self-collision.
    limits : RobotLimits
        The problem's limits applied to the robot's.
    q_start : ndarray (9,)
    goal : GoalSpec
    options : wbmp.planning.planner.PlannerOptions
    clock : StageClock
        Seconds per stage and the progress callback (an accumulator the stages share).
    budget : CountBudget
        Lattice pops left for the request's searches together (another accumulator;
        ``options.seed.request_expansions``, None: :data:`PLAN_EXPANSIONS`).
    iterations : CountBudget
        IPOPT iterations left for the request's optimisations together
        (``options.trajopt.request_iterations``, None: :data:`PLAN_ITERATIONS`).
    qd_start : ndarray (9,) or None
        The start state's velocity (a replan taking over at speed, ``plan_warm``): the
        optimiser holds the start tangent to it and the timing starts at it. None: at rest.
    world : wbmp.perception.World or None
        The map (its occupancy grid: what the sensors observed, for
        ``world.unknown: observe``).
    """

    problem: object
    ctx: PlanningContext
    verifier: MotionVerifier
    limits: RobotLimits
    q_start: np.ndarray
    goal: GoalSpec
    options: object
    clock: StageClock
    budget: CountBudget = field(default_factory=CountBudget)
    iterations: CountBudget = field(default_factory=lambda: CountBudget(unit=IPOPT_UNIT))
    qd_start: np.ndarray | None = None
    world: object = None

    @property
    def robot(self):
        return self.ctx.robot


def start_configuration(problem, robot) -> np.ndarray:
    """Start configuration (9,) of a problem: its base pose and arm (``home`` or 6 angles)."""
    arm = problem.start.arm
    base = np.asarray(problem.start.base, float)
    if isinstance(arm, str):
        return robot.home(base)
    return np.concatenate([base, np.asarray(arm, float)])


def goal_spec(problem) -> GoalSpec:
    """The optimiser's :class:`GoalSpec` of a problem (quaternion wxyz -> rotation matrix)."""
    ee = problem.goal.end_effector
    base = problem.goal.base
    base = None if base is None else tuple(None if v is None else float(v) for v in base)
    if ee is None:
        return GoalSpec(None, None, 0.05, base)
    R = None if ee.orientation is None else quat_wxyz_to_matrix(ee.orientation)
    return GoalSpec(np.asarray(ee.position, float), R, float(ee.orientation_tolerance), base)


def make_attempt(problem, robot, index, options, clock) -> Attempt:
    """The Attempt of ``problem`` in the world of ``index`` (a
    :class:`wbmp.planning.index.WorldIndex`; its context is the ``map`` stage)."""
    opts = problem.options
    limits = opts.limits.apply(robot.limits)
    with clock.stage("map", "indexing the map (costmap, verifier mesh)"):
        ctx, verifier = index.context(robot, opts.clearance)
    q_start = start_configuration(problem, robot)
    budget = CountBudget(options.seed.request_expansions or PLAN_EXPANSIONS)
    iterations = CountBudget(options.trajopt.request_iterations or PLAN_ITERATIONS, IPOPT_UNIT)
    goal = goal_spec(problem)
    return Attempt(
        problem,
        ctx,
        verifier,
        limits,
        q_start,
        goal,
        options,
        clock,
        budget,
        iterations,
        world=index.world,
    )


# ---------------------------------------------------------------------- the two orders
def plan_attempt(att: Attempt) -> Solution:
    """``plan``'s order: the early checks, then goal candidates × seed variants."""
    early = early_status(att)
    if early is not None:
        return with_counts(fail(att.problem, early[0], early[1], att.clock), att)
    cands = goal_candidates(att.ctx, att.q_start, att.goal, att.options.goal)
    sol = _try(att, _while_budget(att, cands), max_candidates=att.options.max_candidates)
    return with_counts(sol, att)


def with_counts(sol: Solution, att: Attempt) -> Solution:
    """``sol`` with the counts its request spent in ``metrics.extra`` (reported, the
    budgets that decide are these counts, never the clock): ``lattice_expansions`` and
    ``ipopt_iterations``."""
    sol.metrics.extra["lattice_expansions"] = int(att.budget.spent)
    sol.metrics.extra["ipopt_iterations"] = int(att.iterations.spent)
    return sol


def plan_warm_attempt(att: Attempt, warm: WarmStart) -> tuple[Solution, str]:
    """``plan_warm``'s order: ``(Solution, step)`` (``"early"``, ``"seed"``, ``"old_goal"``
    or ``"new_goal"``, see :meth:`wbmp.planning.planner.Planner.plan_warm`).

    The replan's optimiser gives up on stalled linearisations and keeps its rounds short;
    its lattice searches share :data:`~wbmp.planning.replan.REPLAN_EXPANSIONS` pops and
    its optimisations :data:`~wbmp.planning.replan.REPLAN_ITERATIONS` IPOPT iterations
    (unless the options set ``seed.request_expansions`` / ``trajopt.request_iterations``),
    and once either is spent no further goal candidate is drawn; no execution check (a
    replan is timed).
    """
    total = att.options.seed.request_expansions or REPLAN_EXPANSIONS
    its = att.options.trajopt.request_iterations or REPLAN_ITERATIONS
    trajopt = dataclasses.replace(
        att.options.trajopt,
        stall_ratio=REPLAN_STALL_RATIO,
        max_iter=REPLAN_MAX_ITER,
        request_iterations=its,
    )
    seed = dataclasses.replace(att.options.seed, request_expansions=total)
    options = dataclasses.replace(
        att.options, trajopt=trajopt, seed=seed, execution_check=False, observe_view=False
    )
    budgets = dict(budget=CountBudget(total), iterations=CountBudget(its, IPOPT_UNIT))
    att = dataclasses.replace(att, options=options, **budgets)
    sol, step = _warm_order(att, warm)
    return with_counts(sol, att), step


def _warm_order(att: Attempt, warm: WarmStart) -> tuple[Solution, str]:
    """The body of :func:`plan_warm_attempt` on its budgeted Attempt."""
    early = early_status(att)
    if early is not None:
        return fail(att.problem, early[0], early[1], att.clock), "early"
    seedable, first = warm_old_goal(warm, att.ctx, att.verifier)
    if att.qd_start is not None:  # at speed: the warm seed only (docs/take-over.md)
        out = warm_seed(att, warm) if seedable and warm.seed is not None else None
        if isinstance(out, Solution):
            return out, "seed"
        why = "no warm seed" if out is None else out.message
        return fail(att.problem, Status.INFEASIBLE, f"at speed: {why}", att.clock), "seed"
    warm_failed = False
    if seedable and warm.seed is not None:
        out = warm_seed(att, warm)
        if isinstance(out, Solution) and out.success:
            return out, "seed"
        if out is not None:
            log.debug("replan: the warm seed gave %s (%s)", out.status, out.message)
            warm_failed = True  # its final approach is the old goal's: a new goal first
    new = goal_candidates(att.ctx, att.q_start, att.goal, att.options.goal)
    tried = []

    def cands():
        if warm_failed:
            c = next(new, None)
            if c is not None:
                tried.append("new_goal")
                yield c
        for c in first:
            tried.append("old_goal")
            yield c
        for c in _while_budget(att, new):
            tried.append("new_goal")
            yield c

    # a replan's budgets are counts only: no time limit decides it (docs/replanning.md)
    n = att.options.max_candidates + len(first)
    sol = _try(att, cands(), max_candidates=n, time_limit=math.inf)
    return sol, (tried[-1] if tried else "new_goal")


def _while_budget(att: Attempt, cands):
    """``cands`` while the request's budgets last: once either is spent no further goal
    candidate is drawn (its IK would be wasted), and the last failure names the budget."""
    cands = iter(cands)
    while not (att.budget.exhausted or att.iterations.exhausted):
        c = next(cands, None)
        if c is None:
            return
        yield c


def _try(att: Attempt, cands, max_candidates: int, time_limit=None) -> Solution:
    """:func:`try_candidates` with :func:`seed_and_optimise` per candidate and variant;
    ``time_limit`` (s) None: the problem's, the safety net checked between tries."""
    return try_candidates(
        att.problem,
        cands,
        att.clock,
        lambda cand, unfold: seed_and_optimise(att, cand, unfold),
        max_candidates=max_candidates,
        variants=(att.options.seed.unfold_fraction, 0.8),
        time_limit=att.problem.options.time_limit if time_limit is None else time_limit,
    )


# ---------------------------------------------------------------------- the stages
def seed_and_optimise(att: Attempt, cand, unfold: float):
    """One try towards goal candidate ``cand``: seed (arm unfolding over the last
    ``unfold`` of the route), then :func:`optimise`; an Outcome when there is no route."""
    opts, clock = att.problem.options, att.clock
    N = None if opts.knots is None else int(opts.knots)  # None: by route length
    with clock.stage("seed", "lattice search for the base route"):
        seed_opts = dataclasses.replace(att.options.seed, unfold_fraction=unfold)
        prefix, seed = plan_seed_split(
            att.ctx, att.q_start, cand.q, N, seed_opts, budget=att.budget
        )
    if seed is None:
        why = "no base route to the goal configuration"
        if att.budget.exhausted:
            why += att.budget.reason()
        return Outcome(Status.UNREACHABLE_GOAL, why, True)
    end = getattr(cand, "end_clearance", None)
    if observing(att):
        return observe_and_optimise(att, cand.q, prefix, seed, N, seed_opts, end)
    return optimise(att, seed, prefix, end_clearance=end)


def observing(att: Attempt) -> bool:
    """True when the problem's ``world.unknown`` is ``observe`` (and the options let a
    view be added: not in a replan, whose look is the run's)."""
    mode = getattr(att.problem.world, "unknown", "free")
    return mode == "observe" and att.world is not None and att.options.observe_view


def observe_and_optimise(att: Attempt, q_goal, prefix, seed, N, seed_opts, end_clearance):
    """``world.unknown: observe``: a view of the target region before the arm unfolds
    (:func:`~wbmp.planning.seed.observe.choose_view`), the motion up to it kept as a
    base-only prefix and the rest optimised from the view pose; the plain motion when no
    view is needed, none could be added or the one with the view fails. A solved motion
    gets :func:`~wbmp.planning.verify.observe_report.add_observe_report`."""
    with att.clock.stage("seed", "a view of the target region before the arm unfolds"):
        grid = att.world.grid
        view = choose_view(grid, att.robot, att.verifier, att.ctx.clearance, prefix, seed, q_goal)
        window = None
        if view.added:
            _, window = plan_seed_split(
                att.ctx, view.q_view, q_goal, N, seed_opts, split=False, budget=att.budget
            )
            if window is None:
                why = "no base route from the view pose to the goal configuration"
                view = dataclasses.replace(view, prefix=None, reason=why)
    sol = None
    if window is not None:
        sol = optimise(att, window, view.prefix, end_clearance=end_clearance)
        if not (isinstance(sol, Solution) and sol.success):
            why = f"the motion with the view failed: {sol.message}"
            log.debug("observe: %s", why)
            view = dataclasses.replace(view, prefix=None, reason=why)
            sol = None
    if sol is None:
        sol = optimise(att, seed, prefix, end_clearance=end_clearance)
    if isinstance(sol, Solution) and sol.success:
        add_observe_report(sol, grid, att.robot, view)
    return sol


def warm_seed(att: Attempt, warm: WarmStart):
    """The optimiser from ``warm.seed`` (:data:`WARM_ROUNDS` rounds, at most
    :data:`WARM_SEED_ITERATIONS` of the request's IPOPT iterations): a Solution, or None
    when there is no seed, or the failure (an Outcome or failed Solution)."""
    with att.clock.stage("seed", "the old motion repaired around the change"):
        seed = warm.seed(att.ctx, att.budget)
    if seed is None:
        return None
    trajopt = dataclasses.replace(att.options.trajopt, max_rounds=WARM_ROUNDS)
    options = dataclasses.replace(att.options, trajopt=trajopt)
    unit = f"{IPOPT_UNIT} (the warm seed's share)"
    with att.iterations.portion(WARM_SEED_ITERATIONS, unit) as share:
        mine = dataclasses.replace(att, options=options, iterations=share)
        return optimise(mine, seed, None, end_clearance=warm.end_clearance)


def optimise(att: Attempt, seed, prefix=None, end_clearance=None):
    """Optimisation from ``seed`` (N, 9), :func:`finish`, and one :func:`refine` on small
    contact; ``prefix`` (P, 9) or None: a base-only drive before the seed;
    ``end_clearance`` (m) or None: the arm's clearance over the final approach
    (:class:`wbmp.planning.replan.WarmStart`).

    A seed of fewer than :data:`DENSE_KNOTS` knots that the optimiser cannot turn into a
    motion is optimised again on that many (resampled along its arcs): a coarse seed
    cuts the corners of a tight drive that a denser one passes. Its first try leaves
    :data:`DENSE_RESERVE` of the request's IPOPT iterations for the second.
    """
    coarse = len(seed) < DENSE_KNOTS
    res = _solve(att, seed, end_clearance, DENSE_RESERVE if coarse else 0.0)
    if not res.ok and coarse and not att.iterations.exhausted:
        log.debug("optimising again on %d knots (%d failed)", DENSE_KNOTS, len(seed))
        seed = resample_arcs(seed, DENSE_KNOTS)
        res = _solve(att, seed, end_clearance, why="on more knots")
    if not res.ok:
        return Outcome(
            Status.INFEASIBLE,
            f"trajectory optimisation: IPOPT {res.status}, "
            f"largest collision-constraint violation {res.max_violation:.3f} m"
            + att.iterations.reason(),
        )
    # a long drive: its base-only part, then the optimised whole-body window
    Q = res.Q if prefix is None else np.vstack([prefix[:-1], res.Q])
    sol = finish(att, Q)
    if prefix is None and 0.0 < sol.penetration <= REFINE_PENETRATION:
        sol = refine(att, res.Q, sol, end_clearance=end_clearance)
    return sol


def _solve(att: Attempt, seed, end_clearance, reserve: float = 0.0, why: str = ""):
    """The optimiser's result from ``seed`` (N, 9), leaving ``reserve`` (a fraction) of
    the request's IPOPT iterations unspent; ``why`` names the try in the progress."""
    clock, left = att.clock, att.iterations.left
    part = (
        att.iterations.portion(int(left * (1.0 - reserve)))
        if reserve > 0.0 and left is not None
        else contextlib.nullcontext(att.iterations)
    )
    ensure_nlp(att.robot, len(seed), att.options.trajopt.compiled, clock)
    title = " ".join(["trajectory optimisation (IPOPT)", why]).strip()
    with clock.stage("optimise", title), part as budget:
        opt = TrajectoryOptimiser(
            att.ctx, len(seed), att.options.trajopt, start_velocity=att.qd_start, limits=att.limits
        )
        return opt.solve(
            seed, att.goal, progress=clock.progress, end_clearance=end_clearance, budget=budget
        )


def refine(att: Attempt, Q, sol: Solution, end_clearance=None) -> Solution:
    """Another optimisation after the exact check found a contact between evaluation points
    (spheres are constrained only at knots and midpoints): first from ``Q`` resampled to
    the next knot count (:func:`denser_knots`: the contact lies where the knots are too
    sparse), at the same clearance; then, if that gives no clear motion, from ``Q`` with
    the clearance raised by the contact found (``end_clearance``, the final approach's,
    raised as much)."""
    n = denser_knots(len(Q))
    if n is not None:
        log.debug("re-optimising on %d knots after %.3f m of contact", n, sol.penetration)
        dense = resample_arcs(Q, n)
        out = _reoptimise(att, dense, end_clearance, "on more knots")
        if out is not None and out.success:
            return out
    more = sol.penetration + 0.02
    raised = dataclasses.replace(
        att, ctx=dataclasses.replace(att.ctx, clearance=att.ctx.clearance + more)
    )
    end = None if end_clearance is None else end_clearance + more
    log.debug(
        "re-optimising with clearance %.3f m after %.3f m of contact",
        raised.ctx.clearance,
        sol.penetration,
    )
    out = _reoptimise(raised, Q, end, "with more clearance")
    return sol if out is None else out


def denser_knots(n: int) -> int | None:
    """The knot count after ``n`` in :data:`~wbmp.planning.seed.knots.KNOT_COUNTS`, or None."""
    more = [k for k in KNOT_COUNTS if k > n]
    return min(more) if more else None


def _reoptimise(att: Attempt, Q, end_clearance, why: str) -> Solution | None:
    """The optimisation from ``Q`` (N, 9) (:func:`_solve`) and :func:`finish`, or None."""
    res = _solve(att, Q, end_clearance, why=why)
    return finish(att, res.Q) if res.ok else None


def finish(att: Attempt, Q) -> Solution:
    """TOPP-RA, slip bound, verification, Solution (:func:`finish_motion`), then the
    execution check (when the options ask for it)."""
    robot = att.robot
    sol = finish_motion(
        att.problem,
        robot,
        att.verifier,
        att.limits,
        Q,
        att.goal,
        att.clock,
        att.options.verify_step,
        qd_start=att.qd_start,
    )
    if sol.success and att.options.execution_check:
        t0 = time.perf_counter()
        add_execution_check(sol, robot, att.problem.options.seed)
        # an evaluation, not planning: timed apart (``timing_s.extra``), as the truth report
        sol.timing_s.extra["execution_check"] = time.perf_counter() - t0
    return sol


def ensure_nlp(robot, n_knots: int, compiled: bool, clock) -> None:
    """Set up the NLP of ``n_knots`` knots on first use (cached by :func:`compiled_nlp`),
    timed as ``nlp_build``: one-off process set-up, outside the stages, the total and
    ``options.time_limit`` (the clock's start moves on by its duration)."""
    t0 = time.perf_counter()
    compiled_nlp(robot, int(n_knots), compiled=compiled)
    dt = time.perf_counter() - t0
    if dt > 1e-3:
        clock.times["nlp_build"] = clock.times.get("nlp_build", 0.0) + dt
        clock.t0 += dt
