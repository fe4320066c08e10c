"""The judge (``wbmp verify``, :mod:`wbmp.judge`) on real solutions and runs of wbmp.

Every bundled problem is solved once by wbmp (module fixture) and the judge must
pass each solution; then one violation at a time is planted into a copy of a
real solution (or into its problem) and the judge must name it: self-collision,
a joint-position limit, the tool orientation, the base goal, rest at both ends,
a wheel-rim speed, continuity, a 0.5 mm graze into a primitive, a contact with
a wall of a ROS map that also has primitives, a contact at a replan of a run;
and the command's exit codes 0 / 1 / 2.
"""

from __future__ import annotations

import ast
import copy
import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from wbmp.judge import JudgeContext, JudgeOptions, judge
from wbmp.judge.collision import clearance
from wbmp.problem import Problem, load_problem

ROOT = Path(__file__).resolve().parents[1]
BUNDLED = sorted(p.stem for p in (ROOT / "problems").glob("*.yaml"))


@pytest.fixture(scope="module")
def solved():
    """name -> (problem, solution document as parsed JSON), each solved once by wbmp."""
    from wbmp.planning import Planner

    planner, out = Planner(), {}
    for name in BUNDLED:
        problem = load_problem(ROOT / "problems" / f"{name}.yaml")
        out[name] = (problem, json.loads(planner.plan(problem).to_json()))
    return out


@pytest.fixture(scope="module")
def runs():
    """name -> (problem, run document) of two scene-changing problems run by ``wbmp run``."""
    from wbmp.run import run

    out = {}
    for name in ("box_dropped", "door_closes"):
        r = run(ROOT / "problems" / "dynamic" / f"{name}.yaml")
        out[name] = (r.problem, json.loads(r.to_json()))
    return out


def variant(problem, edit) -> Problem:
    """A copy of ``problem`` with ``edit(d)`` applied to its plain data."""
    d = problem.to_dict()
    edit(d)
    return Problem.from_dict(d, source=problem.source)


def checks_failed(verdict) -> set:
    return {v.check for v in verdict.violations}


def traj(doc):
    return {k: np.array(doc["trajectory"][k]) for k in ("t", "q", "qd", "qdd")}


def with_traj(doc, **arrays):
    out = copy.deepcopy(doc)
    for k, v in arrays.items():
        out["trajectory"][k] = np.asarray(v).tolist()
    return out


# ----------------------------------------------------------------------------
def test_the_judge_imports_nothing_from_the_planner():
    for f in (ROOT / "wbmp" / "judge").glob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            for n in names:
                assert not n.startswith(("wbmp.planning", "wbmp.run", "coal")), (f.name, n)


@pytest.mark.parametrize("name", BUNDLED)
def test_every_bundled_solution_passes(solved, name):
    problem, doc = solved[name]
    assert doc["status"] == "solved"
    v = judge(problem, doc)
    assert v.ok, v.lines()
    assert v.figures["min_clearance_m"] > 0.0
    assert v.figures["checked_poses"] >= len(doc["trajectory"]["t"])
    if name == "house_counter":  # a ROS map and boxes: both are checked
        assert {"collision_map", "collision_truth"} <= set(v.checks)


def test_a_run_that_replanned_passes_and_a_closed_door_is_a_safe_stop(runs):
    problem, doc = runs["box_dropped"]
    assert doc["replans"] and doc["status"] == "solved"
    v = judge(problem, doc)
    assert v.ok and v.is_run, v.lines()
    problem, doc = runs["door_closes"]
    v = judge(problem, doc)
    assert doc["status"] == "unreachable_goal"
    assert not v.ok and v.safe and checks_failed(v) == {"status"}


def test_a_solution_that_claims_nothing_is_not_ok_but_safe(solved):
    problem, doc = solved["open_room"]
    failed = {**doc, "status": "timeout", "success": False, "trajectory": None}
    v = judge(problem, failed)
    assert not v.ok and v.safe and v.checks == ("status",)


# ---------------------------------------------------------------- planted
def test_self_collision_is_caught(solved):
    from wbmp.robot import load_robot

    problem, doc = solved["open_room"]
    robot = load_robot()
    gm = robot.collision_model
    gd = pin.GeometryData(gm)
    tr = traj(doc)
    rng = np.random.default_rng(3)
    for _ in range(2000):  # an arm pose in collision with the robot itself
        q = tr["q"][-1].copy()
        q[3:] = rng.uniform(robot.lower[3:], robot.upper[3:])
        pin.computeDistances(robot.model, robot.model.createData(), gm, gd, q)
        if min(r.min_distance for r in gd.distanceResults) < -0.02:
            break
    else:
        pytest.fail("no self-colliding arm pose found")
    Q = tr["q"].copy()
    Q[-1] = q
    v = judge(problem, with_traj(doc, q=Q), JudgeOptions(map_cells="never"))
    bad = [x for x in v.violations if x.check == "self_collision"]
    assert bad and bad[0].amount > 0.01 and " / " in bad[0].part
    assert bad[0].t == pytest.approx(tr["t"][-1], abs=0.011)


def test_joint_position_limit_is_caught(solved):
    from wbmp.robot import load_robot

    problem, doc = solved["open_room"]
    upper = load_robot().upper
    tr = traj(doc)
    Q = tr["q"].copy()
    k = len(Q) // 2
    Q[k, 4] = upper[4] + 0.01  # ulm_q2, 10 mrad past its upper limit
    v = judge(problem, with_traj(doc, q=Q))
    bad = [x for x in v.violations if x.check == "joint_position"]
    assert [x.part for x in bad] == ["ulm_q2"]
    assert bad[0].t == pytest.approx(tr["t"][k])
    assert "0.0100 rad outside" in bad[0].message


def test_tool_orientation_is_caught(solved):
    from wbmp.robot import load_robot
    from wbmp.transforms import matrix_to_quat_wxyz, rot_z

    problem, doc = solved["open_room"]
    R_end = load_robot().tool_pose(np.array(doc["trajectory"]["q"][-1]))[:3, :3]

    def aim(angle):
        def edit(d):
            d["goal"]["end_effector"]["orientation"] = list(
                matrix_to_quat_wxyz(R_end @ rot_z(angle)[:3, :3])
            )

        return variant(problem, edit)

    assert judge(aim(0.0), doc).ok  # the orientation it reached
    v = judge(aim(0.2), doc)  # 0.2 rad off, tolerance 0.05 rad
    assert checks_failed(v) == {"goal_orientation"}
    assert v.figures["orientation_error_rad"] == pytest.approx(0.2, abs=1e-6)


def test_base_goal_is_caught(solved):
    problem, doc = solved["open_room"]
    x, y, th = doc["trajectory"]["q"][-1][:3]

    def base(dx, dth):
        def edit(d):
            d["goal"]["base"] = [x + dx, y, th + dth]

        return variant(problem, edit)

    assert judge(base(0.005, 0.01), doc).ok
    v = judge(base(0.1, 0.0), doc)
    assert checks_failed(v) == {"base_goal"}
    assert v.figures["base_goal_error_m"] == pytest.approx(0.1, abs=1e-9)
    v = judge(base(0.0, 0.3), doc)
    assert [x.part for x in v.violations] == ["base_theta"]


def test_rest_at_both_ends_is_caught(solved):
    problem, doc = solved["open_room"]
    tr = traj(doc)
    for k in (0, -1):
        qd = tr["qd"].copy()
        qd[k, 5] = 0.05  # ulm_q3 moving at the first / last sample
        v = judge(problem, with_traj(doc, qd=qd))
        rest = [x for x in v.violations if x.check == "rest"]
        assert [x.part for x in rest] == ["ulm_q3"]
        assert rest[0].t == pytest.approx(tr["t"][k])


def test_wheel_rim_speed_is_caught(solved):
    problem, doc = solved["open_room"]
    planted = copy.deepcopy(doc)
    wheels = planted["trajectory"]["base_cmd"]["wheel_left"]
    k = len(wheels) // 2
    from wbmp.robot import load_robot

    wheels[k] = 1.3 / load_robot().wheel_radius  # a rim speed of 1.3 m/s > 1.2 m/s
    v = judge(problem, planted)
    bad = [x for x in v.violations if x.check == "wheel_rim"]
    assert [x.part for x in bad] == ["left wheel rim"] and "wheel speeds" in bad[0].message
    assert bad[0].amount == pytest.approx(1.3)
    # and through the problem's own limit: the same motion with the rim limited to 0.5 m/s
    slow = variant(problem, lambda d: d["options"].update(limits={"wheel_rim_speed": 0.5}))
    assert "wheel_rim" in checks_failed(judge(slow, doc))


def test_positions_that_do_not_follow_the_velocities_are_caught(solved):
    problem, doc = solved["open_room"]
    tr = traj(doc)
    Q = tr["q"].copy()
    k = len(Q) // 3
    Q[k:, 0] += 0.003  # a 3 mm step of base_x the velocities never make
    v = judge(problem, with_traj(doc, q=Q))
    bad = [x for x in v.violations if x.check == "continuity"]
    assert bad and bad[0].part == "base_x" and bad[0].t == pytest.approx(tr["t"][k - 1])


def _base_box_at(problem, doc, k):
    """Rotation (3, 3), centre (3,) of the base box at sample k."""
    ctx = JudgeContext(problem, map_cells="never")
    R, p, _ = ctx.geometry.placements(np.array(doc["trajectory"]["q"])[[k]])
    g = ctx.geometry.names.index("base_box")
    return ctx.geometry.shapes[g].size, R[0, g], p[0, g]


def _side_box(h, R, p, overlap, name="planted"):
    """A 0.2 m box beside the +y face of a base box (half extents h), ``overlap`` m into it."""
    from wbmp.transforms import matrix_to_quat_wxyz

    c = p + R @ np.array([0.0, h[1] + 0.1 - overlap, 0.0])
    return {
        "type": "box",
        "name": name,
        "size": [0.2, 0.2, 0.2],
        "pose": [*map(float, c), *map(float, matrix_to_quat_wxyz(R))],
    }


def test_a_half_millimetre_graze_into_a_primitive_is_caught(solved):
    problem, doc = solved["open_room"]
    h, R, p = _base_box_at(problem, doc, -1)  # at rest at the end
    for overlap, contact in ((0.0005, True), (-0.0005, False)):
        box = _side_box(h, R, p, overlap)
        planted = variant(problem, lambda d, box=box: d["world"]["obstacles"].append(box))
        v = judge(planted, doc)
        bad = [x for x in v.violations if x.check == "collision_truth"]
        if contact:
            assert [x.part for x in bad] == ["base_box / planted"], v.lines()
            assert 0.0005 - 2e-5 < bad[0].amount < 0.0006  # the approach may graze a bit deeper
            assert "0.5 mm into planted" in bad[0].message
        else:
            assert v.ok, v.lines()
            assert v.figures["min_clearance_truth_m"] == pytest.approx(0.0005, abs=2e-4)


def test_a_wall_of_a_map_with_primitives_is_checked(solved):
    problem, doc = solved["house_counter"]
    ctx = JudgeContext(problem)
    assert ctx.map is not None and ctx.truth  # both: the ROS map's walls and the boxes
    geom = ctx.geometry
    tr = traj(doc)
    R, p, _ = geom.placements(tr["q"])
    g = geom.names.index("base_box")
    d = clearance(geom, g, ctx.map, R[:, g], p[:, g], 2e-4, 0.5)
    k = int(np.argmin(d))
    cell = ctx.map.cell_near(p[k, g])
    step = np.r_[cell[:2] - p[k, g, :2], 0.0]
    step *= (d[k] + 0.03) / np.linalg.norm(step)  # drive the whole motion ~3 cm into the wall
    Q = tr["q"].copy()
    Q[:, :2] += step[:2]
    v = judge(problem, with_traj(doc, q=Q), context=ctx)
    bad = [x for x in v.violations if x.check == "collision_map"]
    assert any(x.part == "base_box / the map" for x in bad), v.lines()
    assert "into the map (cell at" in bad[0].message
    assert "collision_truth" in v.checks


def test_a_contact_at_a_replan_of_a_run_is_caught(runs):
    problem, doc = runs["box_dropped"]
    t_replan = doc["replans"][0]["t"]
    tr = traj(doc)
    k = int(np.searchsorted(tr["t"], t_replan))
    h, R, p = _base_box_at(problem, doc, k)
    box = _side_box(h, R, p, 0.003, name="late_box")

    def edit(d):
        d["world"]["events"] = [*d["world"]["events"], {"at": t_replan, "add": box}]

    planted = variant(problem, edit)
    v = judge(planted, doc)
    bad = [x for x in v.violations if x.check == "collision_truth"]
    assert bad and bad[0].part == "base_box / late_box", v.lines()
    assert bad[0].t >= t_replan - 1e-9
    # the same box present from the start: the judge sees it earlier too
    early = variant(problem, lambda d: d["world"]["events"].append({"at": 0.0, "add": box}))
    assert "collision_truth" in checks_failed(judge(early, doc))


# ---------------------------------------------------------------- command
def test_verify_command_exit_codes(solved, tmp_path, capsys):
    from wbmp.cli import main

    problem_file = str(ROOT / "problems" / "open_room.yaml")
    problem, doc = solved["open_room"]
    good = tmp_path / "good.json"
    good.write_text(json.dumps(doc))
    assert main(["verify", problem_file, str(good)]) == 0
    capsys.readouterr()
    tr = traj(doc)
    Q, qd = tr["q"].copy(), tr["qd"].copy()
    Q[len(Q) // 2, 4] = 3.0  # past ulm_q2's limit
    qd[-1, 3] = 0.1  # not at rest at the end
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(with_traj(doc, q=Q, qd=qd)))
    assert main(["verify", problem_file, str(bad)]) == 1
    out = capsys.readouterr().out.strip().splitlines()
    assert any(line.startswith("joint_position: t = ") and "ulm_q2" in line for line in out)
    assert any(line.startswith("rest: ") for line in out)
    assert main(["verify", problem_file, str(bad), "--json"]) == 1
    verdict = json.loads(capsys.readouterr().out)
    assert not verdict["ok"] and {"joint_position", "rest"} <= {
        x["check"] for x in verdict["violations"]
    }
    shapes = with_traj(doc)
    shapes["trajectory"]["qd"] = shapes["trajectory"]["qd"][:-1]
    cases = {
        "missing.json": None,
        "broken.json": '{"status": "solved", ',
        "shape.json": json.dumps(shapes),
    }
    for name, text in cases.items():
        path = tmp_path / name
        if text is not None:
            path.write_text(text)
        assert main(["verify", problem_file, str(path)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and name in err[0]
        if name == "shape.json":
            assert "trajectory.qd" in err[0]
