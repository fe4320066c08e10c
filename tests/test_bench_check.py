"""The bench's independent check catches each planted violation, and measures distances right.

A 5 x 4 m room (exact sensing) with one 0.8 m box; hand-made trajectories of the
robot driving along +x with a trapezoidal speed profile (the reference passes
every check), and one violation planted in each copy: a drive through the box,
too fast, a speed jump (acceleration), a sideways slide, the tool off its target,
a start elsewhere. Distances are compared with coal on the URDF geometry.
"""

from __future__ import annotations

import dataclasses

import coal
import numpy as np
import pinocchio as pin
import pytest

from wbmp.bench.check import check_solution
from wbmp.perception import build_world
from wbmp.problem import Problem
from wbmp.robot import load_robot
from wbmp.robot.diffdrive import base_commands
from wbmp.solution import BaseCommand, Solution, Trajectory

BOX = {"type": "box", "size": [0.8, 0.8, 0.75], "pose": [3.6, 2.0, 0.375, 1, 0, 0, 0]}
START = (0.8, 1.0, 0.0)  # the reference drives along y = 1.0, 0.6 m beside the box's edge


def make_problem(robot, target):
    return Problem.from_dict(
        {
            "name": "check_room",
            "robot": "robuter_ulm",
            "start": {"base": list(START), "arm": "home"},
            "goal": {"end_effector": {"position": [float(v) for v in target]}},
            "world": {
                "bounds": [[0, 0, 0], [5, 4, 2]],
                "resolution": 0.05,
                "obstacles": [BOX],
                "sensing": {"mode": "exact"},
                "unknown": "free",
            },
        }
    )


def drive(robot, dist=2.5, vmax=0.5, acc=1.0, dt=0.01, y_shift=0.0, lateral=False):
    """Solution of a trapezoidal drive of ``dist`` m along +x (or +y with ``lateral``)."""
    t_acc = vmax / acc
    t_end = dist / vmax + t_acc
    t = np.arange(0.0, t_end + 1e-9, dt)
    t[-1] = t_end
    s = np.where(
        t < t_acc,
        0.5 * acc * t**2,
        np.where(
            t < t_end - t_acc,
            0.5 * acc * t_acc**2 + vmax * (t - t_acc),
            dist - 0.5 * acc * (t_end - t) ** 2,
        ),
    )
    v = np.where(t < t_acc, acc * t, np.where(t < t_end - t_acc, vmax, acc * (t_end - t)))
    q = np.tile(robot.home(START), (len(t), 1))
    qd = np.zeros_like(q)
    axis = 1 if lateral else 0
    q[:, axis] += s
    q[:, 1] += y_shift
    qd[:, axis] = v
    return solution_of(robot, t, q, qd)


def solution_of(robot, t, q, qd):
    cmd = base_commands(q, qd, robot.wheel_radius, robot.half_track)
    tr = Trajectory(t, q, qd, np.zeros_like(q), BaseCommand(**cmd))
    return Solution(problem="check_room", status="solved", trajectory=tr)


@pytest.fixture(scope="module")
def setting():
    robot = load_robot()
    ref = drive(robot)
    target = robot.tool_pose(ref.trajectory.q[-1])[:3, 3]
    problem = make_problem(robot, target)
    world = build_world(problem, robot)
    return robot, problem, world, ref


def coal_min_distance(robot, world, Q) -> float:
    """Smallest coal distance between the URDF geometry and the true primitives over Q."""
    gm = robot.collision_model
    gd = pin.GeometryData(gm)
    best = np.inf
    for prim in world.primitives:
        shape = coal.Box(*np.asarray(prim.size, float))
        T = np.asarray(prim.T, float)
        tp = coal.Transform3s(T[:3, :3].copy(), T[:3, 3].copy())
        for q in Q:
            pin.framesForwardKinematics(robot.model, robot.data, q)
            pin.updateGeometryPlacements(robot.model, robot.data, gm, gd)
            for k, go in enumerate(gm.geometryObjects):
                M = gd.oMg[k]
                tf = coal.Transform3s(M.rotation.copy(), M.translation.copy())
                res = coal.DistanceResult()
                d = coal.distance(go.geometry, tf, shape, tp, coal.DistanceRequest(), res)
                best = min(best, d)
    return float(best)


def test_reference_passes_and_its_clearance_matches_coal(setting):
    robot, problem, world, ref = setting
    chk = check_solution(problem, world, robot, ref)
    assert chk.ok, chk.failures
    d = chk.figures["min_clearance_m"]
    ref_coal = coal_min_distance(robot, world, ref.trajectory.q[::5])
    assert 0.1 < d < 0.5
    assert d == pytest.approx(ref_coal, abs=0.005)  # sampled surfaces: within a few mm
    assert chk.figures["accel_ratio"] == pytest.approx(1.0 / 2.5, rel=0.05)  # 1 of 2.5 m/s²


@pytest.mark.parametrize("primitives", [True, False], ids=["truth", "map"])
def test_collision_is_caught(setting, primitives):
    robot, problem, world, _ = setting
    if not primitives:  # no ground truth: the occupied voxels are the obstacles
        world = dataclasses.replace(world, primitives=[])
    through = drive(robot, y_shift=1.0)  # along y = 2.0, straight through the box
    assert coal_min_distance(robot, setting[2], through.trajectory.q[::10]) < 0
    chk = check_solution(problem, world, robot, through)
    assert not chk.ok and any(f.startswith("collision") for f in chk.failures)
    assert chk.figures["min_clearance_m"] < -0.1


def test_speed_is_caught(setting):
    robot, problem, world, _ = setting
    fast = drive(robot, vmax=1.3, acc=2.0)  # 1.3 m/s > 1 m/s (accelerations within limits)
    chk = check_solution(problem, world, robot, fast)
    assert [f for f in chk.failures if f.startswith("speed")], chk.failures
    assert not any(f.startswith("acceleration") for f in chk.failures)


def test_acceleration_is_caught(setting):
    robot, problem, world, _ = setting
    jerky = drive(robot, vmax=0.5, acc=10.0)  # 10 m/s² > 2.5 m/s², speeds fine
    chk = check_solution(problem, world, robot, jerky)
    assert [f for f in chk.failures if f.startswith("acceleration")], chk.failures
    assert not any(f.startswith("speed") for f in chk.failures)


def test_velocities_that_hide_a_jump_are_caught(setting):
    robot, problem, world, ref = setting
    tr = ref.trajectory
    q = np.array(tr.q)
    q[len(q) // 2 :, 0] += 0.05  # a 5 cm jump in one sample; the velocities say nothing
    chk = check_solution(problem, world, robot, solution_of(robot, tr.t, q, np.array(tr.qd)))
    assert not chk.ok
    assert any(f.startswith(("speed", "acceleration")) for f in chk.failures)


def test_sideways_slip_is_caught(setting):
    robot, problem, world, _ = setting
    slide = drive(robot, dist=0.3, vmax=0.2, acc=0.5, lateral=True)  # θ = 0, moving along y
    chk = check_solution(problem, world, robot, slide)
    assert [f for f in chk.failures if "sideways" in f], chk.failures
    assert chk.figures["lateral_slip_m"] == pytest.approx(0.3, abs=1e-6)


def test_tool_error_is_caught(setting):
    robot, problem, world, ref = setting
    off = problem.goal.end_effector.position
    shifted = make_problem(robot, np.asarray(off) + [0.0, 0.0, 0.05])
    chk = check_solution(shifted, world, robot, ref)
    assert [f for f in chk.failures if f.startswith("tool position")], chk.failures
    assert chk.figures["tool_error_m"] == pytest.approx(0.05, abs=1e-6)


def test_wrong_start_is_caught(setting):
    robot, problem, world, _ = setting
    elsewhere = drive(robot, y_shift=0.1)
    chk = check_solution(problem, world, robot, elsewhere)
    assert [f for f in chk.failures if "start" in f], chk.failures


def test_a_failure_is_never_ok(setting):
    robot, problem, world, _ = setting
    chk = check_solution(problem, world, robot, Solution.failure("x", "timeout", "slow"))
    assert not chk.ok and chk.failures == ("status timeout",)
