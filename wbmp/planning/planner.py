"""The planner: Problem -> World/SDF -> goal -> seed -> trajopt -> timing -> verify -> Solution.

:class:`Planner` keeps what can be reused across problems (the robot, its CasADi
kinematics, the worlds it built and their indexes); the stages and their order are
:mod:`wbmp.planning.pipeline`; :func:`plan` is the one-call API.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from wbmp.planning.attempts import StageClock
from wbmp.planning.goal.ik import GoalOptions
from wbmp.planning.index import IndexedWorlds, WorldIndex
from wbmp.planning.optimise.nlp import compiled_nlp
from wbmp.planning.optimise.trajopt import TrajoptOptions
from wbmp.planning.pipeline import make_attempt, plan_attempt, plan_warm_attempt
from wbmp.planning.replan import REPLAN_MAX_ITER, WarmStart
from wbmp.planning.seed.knots import KNOT_COUNTS
from wbmp.planning.seed.lattice import SeedOptions
from wbmp.planning.startup import first_plan_startup
from wbmp.planning.verify.truth import add_truth_report
from wbmp.planning.verify.unseen_report import add_unseen_report
from wbmp.problem import load_problem
from wbmp.robot import load_robot
from wbmp.solution import Solution


@dataclass(frozen=True)
class PlannerOptions:
    """Options of the whole pipeline (problem ``options`` override knots/clearance/time)."""

    goal: GoalOptions = field(default_factory=GoalOptions)
    seed: SeedOptions = field(default_factory=SeedOptions)
    trajopt: TrajoptOptions = field(default_factory=TrajoptOptions)
    max_candidates: int = 3
    verify_step: float = 0.02
    #: simulate executing the motion (encoder odometry + Kanayama tracking) after planning;
    #: reported in ``metrics`` (``execution_*``), not counted in the planning time
    execution_check: bool = True
    #: after planning, measure the motion against the true primitives (when the problem has
    #: them) and report it (``metrics.min_clearance_truth_m``, a warning on contact); the
    #: planner's decisions never use them (:mod:`wbmp.planning.verify.truth`)
    truth_report: bool = True
    #: with ``world.unknown: observe``, add a view of the target region before the arm
    #: unfolds (:mod:`wbmp.planning.seed.observe`); a replan does not (the run looks)
    observe_view: bool = True


class Planner:
    """Reusable whole-body planner for one robot model.

    Parameters
    ----------
    robot : wbmp.robot.Robot, optional
        Loaded from the first problem when None.
    options : PlannerOptions, optional

    Attributes
    ----------
    worlds : wbmp.planning.index.IndexedWorlds
        Worlds built by :meth:`plan`, one per map source, with their indexes: problems
        in the same map reuse the world and its index.
    """

    def __init__(self, robot=None, options: PlannerOptions | None = None):
        self.robot = robot
        self.options = options or PlannerOptions()
        self.worlds = IndexedWorlds()
        self._given = None  # the index of the last world a caller gave without one

    def robot_for(self, problem):
        """The robot of ``problem`` (the planner's own when it is the same model)."""
        robot = load_robot(problem.robot_path)
        if self.robot is None or self.robot.model_yaml != robot.model_yaml:
            self.robot = robot
        return self.robot

    def index_for(self, world) -> WorldIndex:
        """The index of ``world``: the kept one when the planner built the world or was
        last given it, else a new one (kept until another world is given)."""
        index = self.worlds.of(world)
        if index is None:
            if self._given is None or self._given.world is not world:
                self._given = WorldIndex(world)
            index = self._given
        return index

    def plan(self, problem, progress=None, world=None, index=None) -> Solution:
        """Plan ``problem`` (a :class:`wbmp.problem.Problem`); never raises on planning failure.

        Parameters
        ----------
        progress : callable(stage: str, fraction: float or None, info: str), optional
        world : wbmp.perception.World, optional
            A world already built for this problem (skips the map stage).
        index : wbmp.planning.index.WorldIndex, optional
            The index of ``world`` (its costmap, verifier mesh and contexts), when the
            caller keeps it (e.g. a run, whose map changes); else :meth:`index_for`.
        """
        # the process's start-up (interpreter, imports), booked on its first plan only; the
        # NLP of each knot count is set up on first use (``nlp_build``)
        startup = first_plan_startup()
        robot = self.robot_for(problem)
        clock = StageClock(progress)
        clock.times.update(startup)
        if index is None and world is None:
            with clock.stage("map", "building the occupancy map and SDF (once per map)"):
                index, _ = self.worlds.get(problem, robot, progress=progress)
                index.prepare(robot, problem.options.clearance)
        elif index is None:
            index = self.index_for(world)
        world = index.world
        sol = plan_attempt(make_attempt(problem, robot, index, self.options, clock))
        if self.options.truth_report:
            verifier = index.truth_verifier(robot)
            add_truth_report(sol, world, robot, self.options.verify_step, verifier=verifier)
        add_unseen_report(sol, world, robot, problem)  # a sensed map: the unseen swept volume
        sol.world, sol.problem_spec = world, problem
        if getattr(problem, "source", None) is not None:
            sol.problem_file = str(problem.source)
        return sol

    def prepare(self, problem, replans: bool = False, take_over: bool = False) -> float:
        """Set up the trajectory NLP of every knot count ``problem`` may use (s taken).

        :meth:`plan` sets each up on first use (a few tens of ms per knot count, reported
        as ``nlp_build``); a benchmark calls this once so that no timed plan pays for it.
        ``replans``: also the IPOPT instances of a replan's shorter rounds
        (:data:`wbmp.planning.replan.REPLAN_MAX_ITER`), as ``wbmp run`` does before it
        starts, so that no timed replan pays for them either; ``take_over``: also the NLPs
        with the start-tangent rows (a replan taking over at speed).
        """
        t0 = time.perf_counter()
        robot = self.robot_for(problem)
        k = problem.options.knots
        compiled = self.options.trajopt.compiled
        for n in KNOT_COUNTS if k is None else (int(k),):
            for held in (False, True) if take_over else (False,):
                nlp = compiled_nlp(robot, n, compiled=compiled, start_tangent=held)
                if replans:
                    for warm in (False, True):
                        nlp.solver_with(warm, REPLAN_MAX_ITER)
        return time.perf_counter() - t0

    def plan_warm(
        self, problem, world, warm: WarmStart, index=None, options=None, qd_start=None
    ) -> Solution:
        """Plan ``problem`` (its start: a state at rest, or moving at ``qd_start``) in
        ``world``, reusing an old motion.

        The replan's planning step (:mod:`wbmp.run.replan`), in the order of
        :func:`wbmp.planning.pipeline.plan_warm_attempt`: the early checks (a closed door:
        ``unreachable_goal`` at once); when the map does not hold the old goal
        ``warm.goal`` (its footprint clear, the rest at most
        :data:`wbmp.planning.replan.WARM_GOAL_DEPTH` deep), the optimiser from
        ``warm.seed`` (no goal search, no whole-route search; at most
        :data:`wbmp.planning.replan.WARM_ROUNDS` SCP rounds); when the old goal keeps the
        clearance, a lattice seed to it; then new goal candidates as :meth:`plan`. When
        the warm seed was tried and failed, the first new goal comes before the old goal
        (the warm seed ends in the old goal's final approach, which is then likely
        blocked: in ``wbmp bench --dynamic`` this took the replans that found it so from
        2-2.5 s to under 1 s). No execution check or truth report (they are evaluations,
        and a replan is timed). ``metrics.extra["warm_start"]`` says which step gave the
        result: ``"seed"``, ``"old_goal"``, ``"new_goal"`` or ``"early"``.
        ``index``: the world's :class:`~wbmp.planning.index.WorldIndex` (see :meth:`plan`).
        ``options``: :class:`PlannerOptions` for this replan only (a run's recovery tries
        widen the search, :mod:`wbmp.run.recovery`); None: the planner's.
        ``qd_start`` (9,) or None: the start state's velocity (a replan taking over at
        speed, docs/take-over.md): only the warm seed is tried, its first segments held
        along ``qd_start`` and its timing starting at it; None or zero: from rest.
        """
        robot = self.robot_for(problem)
        index = index if index is not None else self.index_for(world)
        clock = StageClock(None)
        att = make_attempt(problem, robot, index, options or self.options, clock)
        if qd_start is not None and np.abs(np.asarray(qd_start, float)).max() > 0.0:
            att = dataclasses.replace(att, qd_start=np.asarray(qd_start, float))
        sol, used = plan_warm_attempt(att, warm)
        sol.metrics.extra["warm_start"] = used
        sol.world, sol.problem_spec = index.world, problem
        return sol


def plan(problem, progress=None, planner: Planner | None = None, world=None) -> Solution:
    """Plan a whole-body reaching motion for ``problem``.

    Parameters
    ----------
    problem : wbmp.problem.Problem or str or Path
        The problem, or a path to its YAML file.
    progress : callable(stage, fraction, info), optional
    planner : Planner, optional
        Reuse a planner across problems.
    world : World, optional
        A prebuilt world for this problem.

    Returns
    -------
    Solution
        ``status`` says whether and why not it was solved.
    """
    if not hasattr(problem, "world"):
        problem = load_problem(problem)
    return (planner or Planner()).plan(problem, progress=progress, world=world)
