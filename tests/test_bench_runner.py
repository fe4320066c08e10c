"""``wbmp bench`` runner: the table's figures come from independently checked results.

Two tiny 5 x 4 m rooms (exact sensing, one box each, easy reaches) are run
with the four real planners and a planted planner whose "solved" motion
drives the base straight through the box.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from wbmp.bench import runner
from wbmp.bench.report import summarise
from wbmp.solution import BaseCommand, Solution, Trajectory

ROOMS = [
    # name, box centre (x, y), box size, start base, target
    ("tiny_a", (3.6, 2.0), (0.8, 0.8, 0.75), (1.0, 2.0, 0.0), (3.35, 2.0, 0.9)),
    ("tiny_b", (3.4, 1.4), (0.6, 1.0, 0.7), (1.0, 1.4, 0.0), (3.0, 1.4, 0.85)),
]


def _write(tmp_path):
    files = []
    for name, c, size, start, target in ROOMS:
        doc = {
            "name": name,
            "robot": "robuter_ulm",
            "start": {"base": list(start), "arm": "home"},
            "goal": {"end_effector": {"position": list(target)}},
            "world": {
                "bounds": [[0, 0, 0], [5, 4, 2]],
                "resolution": 0.05,
                "obstacles": [
                    {
                        "type": "box",
                        "size": list(size),
                        "pose": [c[0], c[1], size[2] / 2, 1, 0, 0, 0],
                    }
                ],
                "sensing": {"mode": "exact"},
                "unknown": "free",
            },
            "options": {"seed": 0},
        }
        f = tmp_path / f"{name}.yaml"
        f.write_text(yaml.safe_dump(doc))
        files.append(f)
    return files


class PlantedPlanner:
    """Claims ``solved`` for a straight drive at 0.5 m/s along +x, through the box."""

    def __init__(self, robot):
        self.robot = robot

    def plan(self, problem, world=None, progress=None):
        from wbmp.robot.diffdrive import base_commands

        t = np.arange(0, 5.0 + 1e-9, 0.01)
        q = np.tile(self.robot.home(problem.start.base), (len(t), 1))
        q[:, 0] += 0.5 * t
        qd = np.zeros_like(q)
        qd[:, 0] = 0.5
        cmd = base_commands(q, qd, self.robot.wheel_radius, self.robot.half_track)
        tr = Trajectory(t, q, qd, np.zeros_like(q), BaseCommand(**cmd))
        return Solution(problem=problem.name, status="solved", trajectory=tr)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    files = _write(tmp_path_factory.mktemp("bench"))
    planners = ["wbmp", "ompl", "ompl_rs", "sequential", ("planted", PlantedPlanner)]
    return runner.run_bench(files, planners=planners, repeat=1, progress=False, warmup=False)


def test_planted_collision_counts_as_failure(results):
    planted = results.for_planner("planted")
    assert len(planted) == 2
    for r in planted:
        assert r["claimed_success"] and r["status"] == "solved"
        assert not r["check_ok"] and not r["success"]
        assert any("collision" in f for f in r["check_failures"])
        assert r["min_clearance_m"] < 0  # measured by the independent check
    s = summarise(results)["planners"]["planted"]
    assert s["successes"] == 0 and s["claimed_but_failed_check"] == 2
    assert s["motion_time_s"] is None  # figures only from successful results


def test_figures_come_from_checked_records(results):
    summ = summarise(results)
    for name in results.planners:
        recs = results.for_planner(name)
        s = summ["planners"][name]
        assert s["runs"] == 2
        assert s["successes"] == sum(r["success"] for r in recs)
        assert all(r["success"] == (r["status"] == "solved" and r["check_ok"]) for r in recs)
        times = [r["plan_time_s"] for r in recs]
        assert s["plan_time_s"]["median"] == pytest.approx(np.median(times))
        assert s["plan_time_s"]["max"] == pytest.approx(np.max(times))
        ok = [r for r in recs if r["success"]]
        if ok:
            assert s["motion_time_s"] == pytest.approx(np.median([r["motion_time_s"] for r in ok]))
            for r in ok:  # what a success means, measured independently
                assert r["tool_error_m"] <= 0.005 and r["min_clearance_m"] >= -1e-3
                assert r["lateral_slip_m"] <= 0.01
    for name in ("wbmp", "ompl", "ompl_rs", "sequential"):
        assert summ["planners"][name]["successes"] >= 1, (name, results.for_planner(name))
    for other in ("ompl", "ompl_rs", "sequential"):
        ratios = []
        for prob in results.problems:
            a = [r for r in results.records if r["problem"] == prob and r["planner"] == "wbmp"]
            b = [r for r in results.records if r["problem"] == prob and r["planner"] == other]
            if a[0]["success"] and b[0]["success"]:
                ratios.append(a[0]["plan_time_s"] / b[0]["plan_time_s"])
        got = summ["ratios"][other]
        assert got["n_problems"] == len(ratios)
        if ratios:
            assert got["plan_time_ratio"] == pytest.approx(np.median(ratios))
    assert "planted" in summ["ratios"] and summ["ratios"]["planted"]["n_problems"] == 0


def test_json_and_csv(results, tmp_path):
    doc = json.loads(results.save_json(tmp_path / "r.json").read_text())
    assert doc["machine"]["cpu_count"] >= 1 and doc["machine"]["cpu_model"] is not None
    assert doc["versions"]["coal"] and doc["versions"]["ompl"] and doc["versions"]["numpy"]
    assert len(doc["records"]) == 10
    rows = (results.save_csv(tmp_path / "r.csv")).read_text().strip().splitlines()
    assert len(rows) == 1 + 10 and rows[0].startswith("problem,")
