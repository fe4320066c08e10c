"""The page's ``view`` jobs (run in a worker): a problem's scene as meshcat commands.

A view job draws the problem's map and the robot at its start, or, with
``plan``, plans it first and draws the motion (the robot animated along the
trajectory, its route, the target) with :func:`wbmp.viz.build_scene` into a
server-less :class:`wbmp.viz.static.StaticWindow`. The reply carries the
msgpack commands (base64) that the page hands to meshcat's viewer.

Job body (JSON): ``bundled`` (the name of a problem shipped with wbmp) or
``problem`` (a problem as YAML/JSON text or a mapping, confined like a
``POST /v1/plan`` body), ``target`` (3 numbers, m: replaces the goal by a tool
position), ``plan`` (bool).
"""

from __future__ import annotations

import base64
import json
import re

from wbmp.errors import InputError
from wbmp.paths import problems_dir
from wbmp.planning.pipeline import start_configuration
from wbmp.problem import EndEffectorGoal, load_problem
from wbmp.robot import load_robot
from wbmp.serve.limits import cap_time_limit
from wbmp.serve.request import problem_from_body
from wbmp.viz.map_geom import target_marker
from wbmp.viz.scene import build_scene
from wbmp.viz.static import static_visualizer

_NAME = re.compile(r"^[A-Za-z0-9_\-]{1,80}$")


def bundled_problems() -> list[str]:
    """Names of the problems shipped with wbmp (``problems/*.yaml``, sorted)."""

    return sorted(p.stem for p in problems_dir().glob("*.yaml") if _NAME.match(p.stem))


def _problem_of(state: dict, job: dict):
    if job.get("bundled") is not None:
        name = job["bundled"]
        if not isinstance(name, str) or name not in bundled_problems():
            raise InputError(f"unknown bundled problem {str(name)[:60]!r}", field="bundled")

        problem = cap_time_limit(load_problem(problems_dir() / f"{name}.yaml"), state["cap"])
    elif isinstance(job.get("problem"), (str, dict)):
        raw = job["problem"]
        text = json.dumps(raw) if isinstance(raw, dict) else raw
        problem = problem_from_body(text.encode("utf-8"), None, state["root"], state["cap"])
    else:
        raise InputError("expected `bundled` (a problem name) or `problem` (YAML/JSON text)")
    target = job.get("target")
    if target is not None:
        old = problem.goal.end_effector
        tol = {} if old is None else {"position_tolerance": old.position_tolerance}
        try:
            goal = EndEffectorGoal(position=target, **tol)
        except InputError as exc:
            raise InputError(exc.message, field="target") from None
        problem = problem.with_goal(end_effector=goal, base=None)
    return problem


def view_job(state: dict, body: bytes, plan) -> dict:
    """The reply of a view job: ``commands``, ``problem`` (plain data), ``solution`` or None.

    Parameters
    ----------
    state : dict
        The worker's state (``planner``, ``root``, ``cap``).
    body : bytes
        The job (JSON, see the module docstring).
    plan : callable(state, problem) -> (Solution, float)
        How the worker plans (:func:`wbmp.serve.workers.plan_with`).
    """

    try:
        job = json.loads(body.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise InputError(f"expected a JSON object, got invalid JSON ({exc})") from None
    if not isinstance(job, dict):
        raise InputError("expected a JSON object with `bundled` or `problem`")
    problem = _problem_of(state, job)
    planner = state["planner"]
    vis = static_visualizer()
    reply = {"code": 200, "solution": None, "plan_s": None, "problem": _plain(problem)}
    if job.get("plan"):
        sol, reply["plan_s"] = plan(state, problem)
        build_scene(vis, sol, sol.world, planner.robot)
        reply["solution"] = sol.to_json(indent=None)
    else:
        robot = load_robot(problem.robot_path)
        index, _ = planner.worlds.get(problem, robot)
        build_scene(vis, None, index.world, robot, q=start_configuration(problem, robot))
        ee = problem.goal.end_effector
        if ee is not None:
            target_marker(vis, ee.position)
    blobs = vis.window.blobs()
    reply["commands"] = [base64.b64encode(b).decode("ascii") for b in blobs]
    return reply


def _plain(problem) -> dict:
    """What the page shows of a problem: name, bounds, start, goal position (plain data)."""
    ee = problem.goal.end_effector
    return {
        "name": problem.name,
        "bounds": [problem.world.bounds[0].tolist(), problem.world.bounds[1].tolist()],
        "start": problem.start.base.tolist(),
        "target": None if ee is None else ee.position.tolist(),
        "time_limit": problem.options.time_limit,
    }
