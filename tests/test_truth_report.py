"""The planner plans on the map only; the ground truth is measured afterwards (docs/design.md §3).

On the Kinect-sensed ``sim_kinect_room``: removing the true primitives from the
world does not change what the planner returns, and a true obstacle the map
never saw, planted on the planned route, is reported (metric, warning, JSON)
and counted as a failure by the bench's judge.
"""

from __future__ import annotations

import dataclasses

import coal
import numpy as np
import pinocchio as pin
import pytest

from wbmp.bench import runner
from wbmp.paths import problems_dir
from wbmp.perception import build_world
from wbmp.perception.primitives import Box
from wbmp.planning import Planner
from wbmp.problem import Problem, load_problem
from wbmp.robot import load_robot
from wbmp.solution import Solution


@pytest.fixture(scope="module")
def setting():
    robot = load_robot()
    problem = load_problem(problems_dir() / "sim_kinect_room.yaml")
    world = build_world(problem, robot)
    planner = Planner(robot)
    sol = planner.plan(problem, world=world)
    assert sol.success, sol.message
    return robot, problem, world, planner, sol


def _plant_box(robot, q, size=0.3) -> Box:
    """A 0.3 m cube around the base box's front edge at configuration q (9,), on the floor."""
    c = np.array([q[0] + 0.5 * np.cos(q[2]), q[1] + 0.5 * np.sin(q[2]), 0.15])
    T = np.eye(4)
    T[:3, 3] = c
    return Box(np.full(3, size), T)


def _touches(robot, q, box) -> bool:
    """coal collision of the URDF geometry at q with ``box`` (the test's own evidence)."""
    gm = robot.collision_model
    gd = pin.GeometryData(gm)
    pin.framesForwardKinematics(robot.model, robot.data, np.asarray(q, float))
    pin.updateGeometryPlacements(robot.model, robot.data, gm, gd)
    shape = coal.Box(*box.size)
    tb = coal.Transform3s(box.T[:3, :3].copy(), box.T[:3, 3].copy())
    for k, go in enumerate(gm.geometryObjects):
        M = gd.oMg[k]
        res = coal.CollisionResult()
        tf = coal.Transform3s(M.rotation.copy(), M.translation.copy())
        if coal.collide(go.geometry, tf, shape, tb, coal.CollisionRequest(), res):
            return True
    return False


def test_truth_is_reported_after_planning(setting):
    _, _, world, _, sol = setting
    assert world.primitives
    d = sol.metrics.extra["min_clearance_truth_m"]
    assert (
        d > 0
        and "map_missed_obstacle_m" not in sol.metrics.extra
        and not [w for w in sol.warnings if not w.startswith("unseen space")]
    )
    assert sol.metrics.min_clearance_m <= d + 1e-12


def test_acceptance_does_not_change_without_the_truth(setting):
    robot, problem, world, planner, sol = setting
    blind = dataclasses.replace(world, primitives=[])
    other = planner.plan(problem, world=blind)
    assert other.status == sol.status and other.message == sol.message
    np.testing.assert_allclose(other.trajectory.q, sol.trajectory.q, atol=1e-9)
    assert "min_clearance_truth_m" not in other.metrics.extra


def test_planted_true_obstacle_is_reported_and_fails_the_bench(setting):
    robot, problem, world, planner, sol = setting
    q = sol.trajectory.q[len(sol.trajectory.q) // 2]
    box = _plant_box(robot, q)
    assert _touches(robot, q, box)  # the motion passes through it
    planted = dataclasses.replace(world, primitives=[*world.primitives, box])  # same map
    got = planner.plan(problem, world=planted)
    # the planner never sees it: same motion, still "solved"...
    assert got.status == "solved"
    np.testing.assert_allclose(got.trajectory.q, sol.trajectory.q, atol=1e-9)
    # ... but the solution says so
    missed = got.metrics.extra["map_missed_obstacle_m"]
    assert missed > 0.01
    assert got.metrics.extra["min_clearance_truth_m"] == pytest.approx(-missed)
    assert got.warnings and "map missed" in got.warnings[0]
    back = Solution.from_json(got.to_json())  # schema-valid, warning kept
    assert back.warnings == got.warnings
    # and the bench (its judge, told of the same obstacle) counts it as a failure
    spec = {
        "type": "box",
        "size": [float(v) for v in box.size],
        "name": "planted",
        "pose": [*map(float, box.T[:3, 3]), 1.0, 0.0, 0.0, 0.0],
    }
    d = problem.to_dict()
    d["world"]["obstacles"] = [*d["world"]["obstacles"], spec]
    told = Problem.from_dict(d, source=problem.source)
    chk = runner.independent_check(told, planted, robot, got)
    assert not chk.ok and any(v.part.endswith("/ planted") for v in chk.violations), chk.lines()
