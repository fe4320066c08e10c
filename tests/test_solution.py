"""Solution: JSON / CSV round trips, JSON Schema, and the ``wbmp solve`` outputs."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

import wbmp.planning
from wbmp.cli import main
from wbmp.errors import InputError
from wbmp.problem import load_problem
from wbmp.solution import (
    JOINT_NAMES,
    BaseCommand,
    EndEffectorResult,
    JointPath,
    Metrics,
    Solution,
    StageTiming,
    Status,
    Trajectory,
    read_csv,
    validate_solution_json,
)

MINIMAL = Path(__file__).parent / "data" / "problems" / "minimal.yaml"
WHEEL_R, HALF_TRACK = 0.125, 0.28


def _solution(n=51, dt=0.01) -> Solution:
    """A straight drive along x with a cosine speed profile and one arm joint moving."""
    t = np.arange(n) * dt
    T = t[-1]
    s = 0.5 * (1 - np.cos(np.pi * t / T))  # 0 -> 1
    sd = 0.5 * np.pi / T * np.sin(np.pi * t / T)
    sdd = 0.5 * (np.pi / T) ** 2 * np.cos(np.pi * t / T)
    q = np.zeros((n, 9))
    q[:, 0], q[:, 1] = 1.0 + 0.4 * s, 1.0
    q[:, 4] = 0.3 * s
    qd, qdd = np.zeros_like(q), np.zeros_like(q)
    qd[:, 0], qd[:, 4] = 0.4 * sd, 0.3 * sd
    qdd[:, 0], qdd[:, 4] = 0.4 * sdd, 0.3 * sdd
    v, omega = qd[:, 0], np.zeros(n)
    cmd = BaseCommand(
        v=v,
        omega=omega,
        wheel_left=(v - HALF_TRACK * omega) / WHEEL_R,
        wheel_right=(v + HALF_TRACK * omega) / WHEEL_R,
    )
    return Solution(
        problem="minimal",
        status=Status.SOLVED,
        message="",
        path=JointPath(s=np.linspace(0, 1, 5), q=q[:: (n - 1) // 4]),
        trajectory=Trajectory(t=t, q=q, qd=qd, qdd=qdd, base_cmd=cmd),
        end_effector=EndEffectorResult(
            target=[5, 3, 0.9],
            reached=[5.001, 3, 0.9, 1, 0, 0, 0],
            position_error_m=0.001,
            orientation_error_rad=None,
        ),
        metrics=Metrics(
            motion_time_s=T,
            base_path_length_m=0.4,
            arm_path_length_rad=0.3,
            min_clearance_m=0.12,
            max_lateral_speed_mps=0.0,
            extra={"ipopt_iterations": 45},
        ),
        timing_s=StageTiming(
            map=0.1,
            seed=0.02,
            optimise=0.6,
            time_parameterise=0.01,
            verify=0.05,
            total=0.8,
            extra={"goal": 0.02},
        ),
    )


def test_json_round_trip(tmp_path):
    sol = _solution()
    doc = sol.to_dict()
    assert list(doc) == [
        "wbmp_version",
        "problem",
        "success",
        "status",
        "message",
        "joint_names",
        "path",
        "trajectory",
        "end_effector",
        "metrics",
        "timing_s",
    ]
    assert doc["joint_names"] == list(JOINT_NAMES)
    assert doc["metrics"]["ipopt_iterations"] == 45 and doc["timing_s"]["goal"] == 0.02
    back = Solution.from_json(sol.to_json())
    for name in ("t", "q", "qd", "qdd"):
        np.testing.assert_array_equal(getattr(back.trajectory, name), getattr(sol.trajectory, name))
    np.testing.assert_array_equal(
        back.trajectory.base_cmd.wheel_left, sol.trajectory.base_cmd.wheel_left
    )
    assert back.trajectory.q.shape == (51, 9) and back.path.q.shape == (5, 9)
    assert back.to_dict() == doc
    assert back.metrics.extra == {"ipopt_iterations": 45}
    assert back.timing_s["goal"] == 0.02 and back.metrics["min_clearance_m"] == 0.12
    assert back.trajectory.duration == pytest.approx(0.5)
    path = sol.save(tmp_path / "s.json")
    assert Solution.load(path).to_dict() == doc


def test_runtime_attributes_stay_out_of_json():
    sol = _solution()
    sol.world = object()
    sol.problem_spec = load_problem(MINIMAL)
    sol.penetration = 0.01
    doc = json.loads(sol.to_json())
    assert not {"world", "problem_spec", "penetration", "verified"} & set(doc)
    # a Solution carries only the fields it declares
    with pytest.raises(AttributeError):
        sol.anything_else = "runtime"
    assert doc["problem"] == "minimal"


def test_non_finite_metrics_become_null():
    sol = _solution()
    sol.metrics.min_clearance_m = float("inf")
    doc = json.loads(sol.to_json())
    assert doc["metrics"]["min_clearance_m"] is None
    validate_solution_json(doc)


def test_csv_round_trip(tmp_path):
    sol = _solution()
    path = sol.to_csv(tmp_path / "traj.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header[:2] == ["t", "q_base_x"] and header[10] == "qd_base_x"
    assert header[-4:] == ["v", "omega", "wheel_left", "wheel_right"] and len(header) == 23
    assert len(path.read_text().splitlines()) == 1 + len(sol.trajectory)
    tr = read_csv(path)
    for name in ("t", "q", "qd"):
        np.testing.assert_array_equal(getattr(tr, name), getattr(sol.trajectory, name))
    for name in ("v", "omega", "wheel_left", "wheel_right"):
        np.testing.assert_array_equal(
            getattr(tr.base_cmd, name), getattr(sol.trajectory.base_cmd, name)
        )
    # wheel rim speeds agree with v +- l * omega (rad/s = m/s / r)
    np.testing.assert_allclose(tr.base_cmd.wheel_left * WHEEL_R, tr.base_cmd.v)
    assert Solution.read_csv is not None and Solution.from_csv(path).q.shape == (51, 9)


def test_csv_of_failure_has_header_only(tmp_path):
    path = Solution.failure("x", Status.TIMEOUT, "ran out of time").to_csv(tmp_path / "f.csv")
    assert len(path.read_text().splitlines()) == 1
    assert len(read_csv(path)) == 0


def test_failure_constructor():
    f = Solution.failure(
        "minimal",
        Status.GOAL_IN_COLLISION,
        "tool target inside the table",
        timing={"map": 0.1, "total": 0.3, "goal": 0.2},
    )
    assert f.success is False and f.status == "goal_in_collision"
    assert f.timing_s.total == 0.3 and f.timing_s.extra == {"goal": 0.2}
    assert f.trajectory.q.shape == (0, 9) and len(f.trajectory) == 0
    validate_solution_json(f.to_dict())
    assert Solution.from_json(f.to_json()).message == "tool target inside the table"
    with pytest.raises(InputError):
        Solution.failure("x", Status.SOLVED, "")
    with pytest.raises(InputError):
        Solution(problem="x", status="done")
    with pytest.raises(InputError):
        Solution(problem="x", status="timeout", success=True)


def test_schema_accepts_every_status():
    for status in Status.ALL:
        doc = _solution().to_dict()
        doc["status"], doc["success"] = status, status == "solved"
        validate_solution_json(doc)
        assert Solution.from_dict(doc).status == status


def _broken(mutate):
    doc = copy.deepcopy(_solution().to_dict())
    mutate(doc)
    return doc


@pytest.mark.parametrize(
    "mutate, where",
    [
        (lambda d: d.pop("status"), None),
        (lambda d: d.update(status="solvedish"), "status"),
        (lambda d: d["trajectory"]["q"][3].pop(), "trajectory.q[3]"),
        (lambda d: d["path"]["q"].__setitem__(0, [0.0] * 8), "path.q[0]"),
        (lambda d: d.update(success="yes"), "success"),
        (lambda d: d.update(success=False), None),  # contradicts status solved
        (lambda d: d["metrics"].pop("min_clearance_m"), "metrics"),
        (lambda d: d["metrics"].update(note="text"), "metrics.note"),
        (lambda d: d["trajectory"]["base_cmd"].pop("omega"), "trajectory.base_cmd"),
        (lambda d: d.update(extra_field=1), None),
        (lambda d: d["end_effector"].update(target=[1, 2]), "end_effector.target"),
        (lambda d: d["timing_s"].update(total="fast"), "timing_s.total"),
        (lambda d: d.update(joint_names=list(JOINT_NAMES[:8])), "joint_names"),
    ],
)
def test_schema_rejects_broken(mutate, where):
    doc = _broken(mutate)
    with pytest.raises(InputError) as exc:
        validate_solution_json(doc)
    if where is not None:
        assert exc.value.field == where
    with pytest.raises(InputError):
        Solution.from_json(json.dumps(doc))


def test_load_reports_the_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(InputError) as exc:
        Solution.load(bad)
    assert exc.value.file == str(bad)
    bad.write_text(json.dumps(_broken(lambda d: d.pop("status"))))
    with pytest.raises(InputError, match="status"):
        Solution.load(bad)


def test_inconsistent_lengths_rejected():
    doc = _broken(lambda d: d["trajectory"]["t"].pop())
    with pytest.raises(InputError) as exc:
        Solution.from_dict(doc)
    assert exc.value.field.startswith("trajectory.")


# ------------------------------------------------------------------ wbmp solve outputs


def _run_solve(tmp_path, capsys, *extra):
    out_json, out_csv = tmp_path / "sol.json", tmp_path / "traj.csv"
    rc = main(["solve", str(MINIMAL), "-o", str(out_json), "--csv", str(out_csv), *extra])
    out, err = capsys.readouterr()
    return rc, out, err, out_json, out_csv


def test_solve_output_plumbing(tmp_path, capsys, monkeypatch):
    """The CLI layer alone, with a stand-in ``plan``: files, --json stdout, exit codes."""
    calls = []

    def stand_in(problem, progress=None):
        for stage in ("map", "seed", "optimise", "time_parameterise", "verify"):
            progress(stage, None, "")
            progress(stage, 1.0, "done")
        calls.append(problem.name)
        return _solution()

    monkeypatch.setattr(wbmp.planning, "plan", stand_in, raising=False)
    rc, out, err, out_json, out_csv = _run_solve(tmp_path, capsys, "--json")
    assert rc == 0 and calls == ["minimal"]
    assert Solution.from_json(out).status == "solved"  # stdout holds the JSON only
    assert Solution.load(out_json).to_dict() == json.loads(out)
    assert len(read_csv(out_csv)) == 51
    assert "status" in err and "solved" in err  # the table went to stderr
    rc, out, err, *_ = _run_solve(tmp_path, capsys)
    assert rc == 0 and "min clearance" in out and "120 mm" in out
    monkeypatch.setattr(
        wbmp.planning,
        "plan",
        lambda p, progress=None: Solution.failure(
            p.name, Status.UNREACHABLE_GOAL, "no arm pose reaches the target"
        ),
        raising=False,
    )
    rc, out, err, out_json, _ = _run_solve(tmp_path, capsys, "--quiet")
    assert rc == 1 and out == "" and err == ""
    assert Solution.load(out_json).status == "unreachable_goal"


def test_solve_html_without_viz(tmp_path, capsys, monkeypatch):
    import wbmp.viz

    monkeypatch.setattr(wbmp.planning, "plan", lambda p, progress=None: _solution(), raising=False)
    if hasattr(wbmp.viz, "save_html"):
        monkeypatch.delattr(wbmp.viz, "save_html")
    rc, _, err, *_ = _run_solve(tmp_path, capsys, "--quiet", "--html", str(tmp_path / "v.html"))
    assert rc == 1 and "wbmp.viz.save_html" in err


@pytest.mark.skipif(not hasattr(wbmp.planning, "plan"), reason="wbmp.planning.plan not written")
def test_solve_minimal_end_to_end(tmp_path, capsys):
    rc, out, err, out_json, out_csv = _run_solve(tmp_path, capsys, "--json")
    sol = Solution.from_json(out)
    assert rc == (0 if sol.success else 1)
    assert sol.status == "solved", sol.message
    problem = load_problem(MINIMAL)
    np.testing.assert_allclose(sol.trajectory.q[0, :3], problem.start.base, atol=1e-9)
    dt = np.diff(sol.trajectory.t)
    # every sample_dt from t = 0; the last sample is the motion's exact end
    np.testing.assert_allclose(dt[:-1], problem.options.sample_dt, atol=1e-9)
    assert 0.0 < dt[-1] <= problem.options.sample_dt + 1e-9
    assert sol.end_effector.position_error_m <= problem.goal.end_effector.position_tolerance
    assert sol.metrics.min_clearance_m >= 0.0
    tr = read_csv(out_csv)
    np.testing.assert_array_equal(tr.q, sol.trajectory.q)
    assert Solution.load(out_json).to_dict() == sol.to_dict()
