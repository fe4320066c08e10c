"""Planner statuses (issue 4): impossible problems are named, quickly, without raising.

Each problem is built in code in a small open room. The premise of each test
(start box overlaps the robot, target inside an obstacle, ...) is checked here
with coal / geometry before the planner's answer is judged. A warm-up plan runs
first so that the one-off NLP construction is not counted in the 2 s budget
(``solution.timing_s.total``, the planner's own wall clock of the plan call).
"""

from __future__ import annotations

import time

import coal
import numpy as np
import pinocchio as pin
import pytest

from wbmp.planning import Planner
from wbmp.problem import Problem
from wbmp.robot import load_robot
from wbmp.solution import Status

DECIDE_S = 2.0  # s: an impossible problem is decided within this planning time
START = [1.0, 1.0, 0.0]


def box(size, x, y, z):
    return {"type": "box", "size": list(size), "pose": [x, y, z, 1, 0, 0, 0]}


ROOM = [
    box([6.0, 0.1, 2.0], 3.0, 0.05, 1.0),
    box([6.0, 0.1, 2.0], 3.0, 4.95, 1.0),
    box([0.1, 5.0, 2.0], 0.05, 2.5, 1.0),
    box([0.1, 5.0, 2.0], 5.95, 2.5, 1.0),
]
TABLE = box([1.0, 0.8, 0.75], 4.0, 3.5, 0.375)  # x 3.5..4.5, y 3.1..3.9, z 0..0.75


def make_problem(goal, obstacles=(), start=START, top=2.0, name="status", xmax=6.0):
    return Problem.from_dict(
        {
            "name": name,
            "start": {"base": list(start), "arm": "home"},
            "goal": goal,
            "world": {
                "bounds": [[0, 0, 0], [xmax, 5, top]],
                "resolution": 0.05,
                "obstacles": ROOM + list(obstacles),
                "sensing": {"mode": "exact"},
                "unknown": "free",
            },
            "options": {"seed": 0},
        }
    )


@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.fixture(scope="module")
def planner(robot):
    p = Planner(robot)
    warm = p.plan(make_problem({"end_effector": {"position": [4.0, 3.0, 0.9]}}, [TABLE]))
    assert warm.status == Status.SOLVED, f"warm-up: {warm.status} ({warm.message})"
    return p


def timed_plan(planner, problem):
    t0 = time.perf_counter()
    sol = planner.plan(problem)
    wall = time.perf_counter() - t0
    return sol, wall


def assert_decided(sol, wall, expected):
    assert sol.status == expected, f"expected {expected}, got {sol.status} ({sol.message})"
    assert not sol.success
    assert sol.message, "a failure must say why"
    assert sol.timing_s.total < DECIDE_S, (
        f"{expected} decided in {sol.timing_s.total:.2f} s (wall {wall:.2f} s) > {DECIDE_S} s"
    )


def robot_touches_box(robot, q, spec) -> bool:
    """coal: does any URDF collision geometry at ``q`` touch the box obstacle ``spec``?"""
    model, data = robot.model, robot.model.createData()
    gm = robot.collision_model
    gd = pin.GeometryData(gm)
    pin.framesForwardKinematics(model, data, np.asarray(q, float))
    pin.updateGeometryPlacements(model, data, gm, gd)
    b = coal.Box(*spec["size"])
    Tb = coal.Transform3s(np.eye(3), np.asarray(spec["pose"][:3], float))
    for g, M in zip(gm.geometryObjects, gd.oMg, strict=True):
        Tg = coal.Transform3s(M.rotation.copy(), M.translation.copy())
        res = coal.CollisionResult()
        if coal.collide(g.geometry, Tg, b, Tb, coal.CollisionRequest(), res):
            return True
    return False


def inside_box(p, spec) -> bool:
    c = np.asarray(spec["pose"][:3], float)
    return bool(np.all(np.abs(np.asarray(p, float) - c) < np.asarray(spec["size"]) / 2))


# ----------------------------------------------------------------------------
def test_enclosed_target_is_unreachable(planner, robot):
    # four 2 m walls around a 1.0 x 1.0 m pen centred on (4.0, 2.5): the base (1.025 x 0.68 m)
    # cannot enter, and 2 m walls cannot be reached over.
    cx, cy, inner, t = 4.0, 2.5, 1.0, 0.1
    h = inner / 2 + t / 2
    pen = [
        box([inner + 2 * t, t, 2.0], cx, cy - h, 1.0),
        box([inner + 2 * t, t, 2.0], cx, cy + h, 1.0),
        box([t, inner, 2.0], cx - h, cy, 1.0),
        box([t, inner, 2.0], cx + h, cy, 1.0),
    ]
    target = [cx, cy, 0.8]
    assert not any(inside_box(target, b) for b in pen)
    sol, wall = timed_plan(planner, make_problem({"end_effector": {"position": target}}, pen))
    assert_decided(sol, wall, Status.UNREACHABLE_GOAL)


def test_start_inside_a_box(planner, robot):
    obstacle = box([1.0, 1.0, 0.75], START[0], START[1], 0.375)
    assert robot_touches_box(robot, robot.home(START), obstacle)
    sol, wall = timed_plan(
        planner, make_problem({"end_effector": {"position": [4.0, 3.0, 0.9]}}, [obstacle, TABLE])
    )
    assert_decided(sol, wall, Status.START_IN_COLLISION)


def test_target_inside_an_obstacle(planner):
    target = [4.0, 3.5, 0.4]
    assert inside_box(target, TABLE)
    sol, wall = timed_plan(planner, make_problem({"end_effector": {"position": target}}, [TABLE]))
    assert_decided(sol, wall, Status.GOAL_IN_COLLISION)


def test_target_too_high(planner):
    sol, wall = timed_plan(
        planner, make_problem({"end_effector": {"position": [3.0, 2.5, 2.5]}}, [TABLE], top=3.0)
    )
    assert_decided(sol, wall, Status.UNREACHABLE_GOAL)


def test_goal_base_inside_a_box(planner, robot):
    goal_base = [4.0, 3.5, 0.0]
    assert robot_touches_box(robot, robot.home(goal_base), TABLE)
    sol, wall = timed_plan(planner, make_problem({"base": goal_base}, [TABLE]))
    assert_decided(sol, wall, Status.GOAL_IN_COLLISION)


def test_goal_beyond_reach_returns_a_status(planner):
    # a fixed base pose 3 m away from the end-effector target: no arm reaches that far
    problem = make_problem(
        {"end_effector": {"position": [5.0, 4.0, 0.9]}, "base": [1.5, 1.5, 0.0]}, [TABLE]
    )
    sol, wall = timed_plan(planner, problem)  # must not raise
    assert sol.status in Status.ALL
    assert sol.status != Status.SOLVED, "a 3 m reach from a fixed base cannot be solved"
    assert not sol.success
    assert sol.message
    assert len(sol.trajectory.t) == 0 or sol.success


def test_target_in_open_space_outside_the_room_returns_a_status(planner):
    # the planning volume extends to x = 10 m, the walled room ends at x = 6 m: the target at
    # x = 9 m is free space 3 m beyond a 2 m wall the base cannot pass
    problem = make_problem({"end_effector": {"position": [9.0, 2.5, 0.9]}}, [TABLE], xmax=10.0)
    sol, wall = timed_plan(planner, problem)  # must not raise
    assert_decided(sol, wall, Status.UNREACHABLE_GOAL)
