"""The judge on hand-made drives, and its distances and contact tests against coal.

A 5 x 4 m room (exact sensing) with one 0.8 m box; hand-made trajectories of the
robot driving along +x with a trapezoidal speed profile (the reference passes
every check), and one violation planted in each copy: a drive through the box
(checked against the primitive and against the map's cells), too fast, a speed
jump (acceleration), a sideways slide, the tool off its target, a start
elsewhere. Distances, and the exact contact tests of :mod:`wbmp.judge.exact`,
are compared with coal on random shapes. (Real solutions: tests/test_judge.py.)
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest

from wbmp.judge import JudgeOptions, judge
from wbmp.judge.exact import (
    Polytope,
    box_box_separation,
    box_polytope_separation,
    segment_clearance,
)
from wbmp.judge.shapes import Shape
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


def check_solution(problem, world, robot, solution, map_cells="auto"):
    """The judge's verdict on a Solution object (as its JSON document)."""
    import json

    return judge(problem, json.loads(solution.to_json()), JudgeOptions(map_cells=map_cells))


def failures(v) -> list:
    return [x.check for x in v.violations]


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
    assert chk.ok, chk.lines()
    d = chk.figures["min_clearance_m"]
    ref_coal = coal_min_distance(robot, world, ref.trajectory.q[::5])
    assert 0.1 < d < 0.5
    assert d == pytest.approx(ref_coal, abs=0.005)  # sampled surfaces: within a few mm
    assert chk.figures["accel_ratio"] == pytest.approx(1.0 / 2.5, rel=0.05)  # 1 of 2.5 m/s²


@pytest.mark.parametrize("cells", ["auto", "always"], ids=["truth", "truth_and_map"])
def test_collision_is_caught(setting, cells):
    robot, problem, world, _ = setting
    through = drive(robot, y_shift=1.0)  # along y = 2.0, straight through the box
    assert coal_min_distance(robot, world, through.trajectory.q[::10]) < 0
    chk = check_solution(problem, world, robot, through, map_cells=cells)
    assert not chk.ok and "collision_truth" in failures(chk)
    assert chk.figures["min_clearance_truth_m"] < -0.1
    if cells == "always":  # the map the box implies (its voxels as cubes) is checked too
        assert "collision_map" in failures(chk)
        assert chk.figures["min_clearance_map_m"] < -0.02  # depth into one 5 cm cell


def test_speed_is_caught(setting):
    robot, problem, world, _ = setting
    fast = drive(robot, vmax=1.3, acc=2.0)  # 1.3 m/s > 1 m/s (accelerations within limits)
    chk = check_solution(problem, world, robot, fast)
    assert "velocity" in failures(chk), chk.lines()
    assert "acceleration" not in failures(chk)


def test_acceleration_is_caught(setting):
    robot, problem, world, _ = setting
    jerky = drive(robot, vmax=0.5, acc=10.0)  # 10 m/s² > 2.5 m/s², speeds fine
    chk = check_solution(problem, world, robot, jerky)
    assert "acceleration" in failures(chk), chk.lines()
    assert "velocity" not in failures(chk)


def test_velocities_that_hide_a_jump_are_caught(setting):
    robot, problem, world, ref = setting
    tr = ref.trajectory
    q = np.array(tr.q)
    q[len(q) // 2 :, 0] += 0.05  # a 5 cm jump in one sample; the velocities say nothing
    chk = check_solution(problem, world, robot, solution_of(robot, tr.t, q, np.array(tr.qd)))
    assert not chk.ok
    assert {"velocity", "continuity"} <= set(failures(chk))


def test_sideways_slip_is_caught(setting):
    robot, problem, world, _ = setting
    slide = drive(robot, dist=0.3, vmax=0.2, acc=0.5, lateral=True)  # θ = 0, moving along y
    chk = check_solution(problem, world, robot, slide)
    assert "slip" in failures(chk), chk.lines()
    assert chk.figures["lateral_slip_m"] == pytest.approx(0.3, abs=1e-6)


def test_tool_error_is_caught(setting):
    robot, problem, world, ref = setting
    off = problem.goal.end_effector.position
    shifted = make_problem(robot, np.asarray(off) + [0.0, 0.0, 0.05])
    chk = check_solution(shifted, world, robot, ref)
    assert failures(chk) == ["goal_position"], chk.lines()
    assert chk.figures["tool_error_m"] == pytest.approx(0.05, abs=1e-6)


def test_wrong_start_is_caught(setting):
    robot, problem, world, _ = setting
    elsewhere = drive(robot, y_shift=0.1)
    chk = check_solution(problem, world, robot, elsewhere)
    assert "start" in failures(chk), chk.lines()


def test_a_failure_is_never_ok(setting):
    robot, problem, world, _ = setting
    chk = check_solution(problem, world, robot, Solution.failure("x", "timeout", "slow"))
    assert not chk.ok and failures(chk) == ["status"]


# ----------------------------------------------------------------------------
def _rot(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return pin.Quaternion(*q).toRotationMatrix()


def _coal_signed(a, Ta, b, Tb) -> float:
    req = coal.DistanceRequest()
    req.enable_signed_distance = True
    tf = [coal.Transform3s(R.copy(), p.copy()) for R, p in (Ta, Tb)]
    return coal.distance(a, tf[0], b, tf[1], req, coal.DistanceResult())


def test_exact_contact_tests_agree_with_coal():
    """Box-box and box-cylinder: the separating-axis value is minus the penetration depth
    when they overlap; capsule-box: the golden-section clearance has coal's sign, and its
    value when apart."""
    rng = np.random.default_rng(0)
    for _ in range(60):
        hA, hB = rng.uniform(0.05, 0.5, 3), rng.uniform(0.05, 0.5, 3)
        A = (_rot(rng), rng.normal(size=3) * 0.3)
        B = (_rot(rng), rng.normal(size=3) * 0.3 + [0.5, 0, 0])
        s = box_box_separation(hA, A[0][None], A[1][None], hB, B[0][None], B[1][None])[0]
        d = _coal_signed(coal.Box(*(2 * hA)), A, coal.Box(*(2 * hB)), B)
        assert (s > 0) == (d > 0)
        if d <= 0:
            assert s == pytest.approx(d, abs=1e-9)
        r, hh = rng.uniform(0.05, 0.4), rng.uniform(0.1, 0.5)
        poly = Polytope.cylinder_prism(r, hh, B[0], B[1], 5e-5)
        s = box_polytope_separation(hA, A[0][None], A[1][None], poly)[0]
        d = _coal_signed(coal.Box(*(2 * hA)), A, coal.Cylinder(r, 2 * hh), B)
        if d <= 0:
            assert d - 1e-6 <= s <= d + 5e-5 + 1e-6  # the inscribed prism: <= 0.05 mm shallower
        elif s > 0:
            assert d > 0
        cr, L = rng.uniform(0.02, 0.1), rng.uniform(0.05, 0.3)
        box = Shape("box", hB)

        def sdf(W, box=box, B=B):
            return box.sdf((W - B[1]) @ B[0])

        c = segment_clearance(sdf, A[1][None], A[0][:, 2][None], L, cr)[0]
        d = _coal_signed(coal.Capsule(cr, 2 * L), A, coal.Box(*(2 * hB)), B)
        assert (c > 0) == (d > 0)
        if d > 0:
            assert c == pytest.approx(d, abs=1e-7)


def _coal_clearances(robot, R, p, g, shapes):
    """coal signed distance (n,) of URDF geometry g posed at (R, p) to [(shape, T)]."""
    geo = robot.collision_model.geometryObjects[g].geometry
    out = np.full(len(R), 0.5)
    for i in range(len(R)):
        for shape, T in shapes:
            out[i] = min(out[i], _coal_signed(geo, (R[i], p[i]), shape, (T[:3, :3], T[:3, 3])))
    return out


def _agree(d, ref, tol=2e-4, error=0.0):
    """The judge's clearances d and coal's ref agree on contact and bound it from above."""
    assert not np.any((ref < -tol) & (d >= -tol + error)), "a contact the judge missed"
    assert not np.any((d < -tol + error) & (ref >= 0.0)), "a contact that is not there"
    apart = (ref > 0) & (ref < 0.15)
    assert np.all(d[apart] >= ref[apart] - 2e-6)  # sampling only over-estimates ...
    assert np.all(d[apart] <= ref[apart] + 0.0145)  # ... by at most its covering radius


def test_judge_clearances_agree_with_coal_on_random_poses():
    from wbmp.judge.collision import RobotGeometry, clearance
    from wbmp.judge.obstacles import PrimitiveObstacle
    from wbmp.judge.voxels import VoxelObstacles
    from wbmp.perception.primitives import Box, Cylinder, Sphere

    robot = load_robot()
    geom = RobotGeometry(robot)
    rng = np.random.default_rng(5)
    Q = np.array([robot.random_configuration(rng) for _ in range(60)])
    Q[:, :2] = rng.uniform(-1.0, 1.0, (60, 2))
    R, p, _ = geom.placements(Q)
    T = np.eye(4)
    T[:3, :3] = pin.utils.rpyToMatrix(0.0, 0.0, 0.4)
    T[:3, 3] = [0.1, -0.1, 0.5]
    prims = [
        (Box(np.array([0.5, 0.3, 0.6]), T), coal.Box(0.5, 0.3, 0.6)),
        (Cylinder(radius=0.2, height=0.8, T=T), coal.Cylinder(0.2, 0.8)),
        (Sphere(radius=0.25, T=T), coal.Sphere(0.25)),
    ]
    contacts = 0
    for prim, shape in prims:
        ob = PrimitiveObstacle(prim, "x")
        for g in range(len(geom.names)):
            d = clearance(geom, g, ob, R[:, g], p[:, g], 2e-4, 0.5)
            ref = _coal_clearances(robot, R[:, g], p[:, g], g, [(shape, T)])
            _agree(d, ref, error=ob.error)
            contacts += int((ref < 0).sum())
    # map cells: a wall and a pillar of 5 cm cubes
    mask = np.zeros((24, 24, 20), bool)
    mask[14, :, :] = True
    mask[6:8, 6:8, :14] = True
    cells = VoxelObstacles(mask, np.array([-0.6, -0.6, 0.0]), 0.05)
    cubes = []
    for c in cells.centres:
        Tc = np.eye(4)
        Tc[:3, 3] = c
        cubes.append((coal.Box(0.05, 0.05, 0.05), Tc))
    Qm = Q[:12].copy()
    Qm[:, :2] = rng.uniform(-0.4, 0.4, (12, 2))
    R, p, _ = geom.placements(Qm)
    for g in range(len(geom.names)):
        d = clearance(geom, g, cells, R[:, g], p[:, g], 2e-4, 0.5)
        _agree(d, _coal_clearances(robot, R[:, g], p[:, g], g, cubes))
    assert contacts > 20
