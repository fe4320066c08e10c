"""Witnesses: is a generated problem solvable by *any* planner of the bench?

A generated problem is kept for a test split when some planner of the bench
(``wbmp``, ``ompl``, ``ompl_rs``, ``sequential``: :data:`wbmp.bench.runner.PLANNERS`)
solves it **and** the judge accepts that solution. The planners are asked in
order and the first accepted solution is the witness; the planner under test is
therefore not the one that decides which problems exist.

Every witness decision goes through :func:`judge_solution` (one function, so the
judge can be swapped in one place).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from wbmp.bench.runner import DEFAULT_PLANNERS, PLANNERS
from wbmp.errors import InputError
from wbmp.judge import JudgeContext, judge
from wbmp.perception import build_world
from wbmp.robot import load_robot

log = logging.getLogger("wbmp")

#: the planners asked for a witness, in this order (the first accepted solution wins)
WITNESS_PLANNERS = DEFAULT_PLANNERS

_PLANNERS: dict = {}


@dataclass(frozen=True)
class Witness:
    """Outcome of :func:`witnessed`.

    Attributes
    ----------
    ok : bool
        Some planner solved the problem and the judge accepted the solution.
    planner : str or None
        The planner whose solution is the witness.
    tried : dict
        Planner name -> what happened (``"accepted"``, ``"status <s>"`` or
        ``"rejected: <reasons>"``), for every planner asked.
    base_route : tuple
        The witness's base positions ``((x, y), ...)`` in m (empty when none).
    cpu_s : float
        CPU seconds (``time.process_time``) spent on the solves and the judge.
    trajectory : wbmp.solution.Trajectory or None
        The witness's motion.
    """

    ok: bool
    planner: str | None
    tried: dict = field(default_factory=dict)
    base_route: tuple = ()
    cpu_s: float = 0.0
    trajectory: object = None


def judge_solution(problem, world, robot, solution) -> tuple:
    """The judge's verdict on one solution: ``(ok, reasons)`` (:func:`wbmp.judge.judge`,
    code that shares nothing with any planner; ``reasons`` are its violation lines)."""
    v = judge(problem, solution.to_dict(), context=JudgeContext(problem, robot, world=world))
    return bool(v.ok), tuple(v.lines())


def _planner(name, robot):
    if name not in PLANNERS:
        raise InputError(
            f"unknown planner {name!r}; expected one of {', '.join(PLANNERS)}", field="witness"
        )
    key = (name, id(robot))
    if key not in _PLANNERS:
        _PLANNERS[key] = PLANNERS[name](robot)
    return _PLANNERS[key]


def witnessed(problem, planners=WITNESS_PLANNERS, robot=None) -> Witness:
    """Ask ``planners`` in turn for a solution of ``problem`` the judge accepts.

    Parameters
    ----------
    problem : wbmp.problem.Problem
        Planned in its scene at t = 0 (events are ignored, as by ``wbmp solve``).
    planners : sequence of str
        Names in :data:`wbmp.bench.runner.PLANNERS`.
    robot : wbmp.robot.Robot, optional
        Loaded from ``problem.robot`` when None.

    Returns
    -------
    Witness
    """

    t0 = time.process_time()
    robot = robot or load_robot(problem.robot_path)
    world = build_world(problem, robot)
    tried = {}
    for name in planners:
        sol = _planner(name, robot).plan(problem, world=world)
        if sol.status != "solved":
            tried[name] = f"status {sol.status}"
            continue
        ok, reasons = judge_solution(problem, world, robot, sol)
        if not ok:
            tried[name] = "rejected: " + "; ".join(reasons)
            continue
        tried[name] = "accepted"
        xy = np.asarray(sol.trajectory.q, float)[:, :2]
        route = tuple((round(float(x), 3), round(float(y), 3)) for x, y in xy)
        log.info("%s witnessed by %s", problem.name, name)
        return Witness(True, name, tried, route, time.process_time() - t0, sol.trajectory)
    return Witness(False, None, tried, (), time.process_time() - t0)
