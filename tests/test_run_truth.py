"""A run tells the truth: a motion that enters an obstacle present at its time is reported
(per-sample clearance, a warning), is not a success, and ``wbmp run`` exits 1."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

from wbmp.cli import main
from wbmp.perception.primitives import primitive_from_spec
from wbmp.planning.verify.coal_check import MotionVerifier
from wbmp.problem import load_problem
from wbmp.robot import load_robot
from wbmp.run.true_clearance import CONTACT_TOL, contact_warning
from wbmp.schemas.events import obstacles_at

BOX = Path(__file__).resolve().parents[1] / "problems" / "dynamic" / "box_dropped.yaml"


def test_contact_warning_says_when_and_how_deep():
    t = np.arange(6) * 0.1
    assert contact_warning(t, [0.3, 0.1, np.nan, 0.0, -CONTACT_TOL / 2, 0.2]) is None
    w = contact_warning(t, [0.3, -0.01, np.nan, -0.04, 0.05, -0.002])
    assert "t = 0.10 s to t = 0.50 s" in w and "deepest 40 mm at t = 0.30 s" in w


def test_unseen_box_hit_is_reported_and_fails_the_run(tmp_path):
    """box_dropped with frames every 10 s: no frame (and no sonar check) before the motion
    ends, so the robot drives into the box dropped on its route at 0.5 s."""
    spec = yaml.safe_load(BOX.read_text())
    spec["world"]["sensing"]["rate"] = 0.1
    prob = tmp_path / "blind.yaml"
    prob.write_text(yaml.safe_dump(spec))
    out = tmp_path / "run.json"
    code = main(["run", str(prob), "-o", str(out), "-q"])
    d = json.loads(out.read_text())
    assert code == 1 and d["success"] is False and d["status"] == "infeasible"
    assert d["message"].startswith("reached the goal, but contact with the true scene")
    assert len(d["warnings"]) == 1 and "contact with the true scene" in d["warnings"][0]
    assert not d["replans"]
    tc = d["true_clearance"]
    assert tc["t"] == d["trajectory"]["t"] and len(tc["clearance_m"]) == len(tc["t"])
    c = np.array([np.nan if v is None else v for v in tc["clearance_m"]])
    assert d["metrics"]["min_clearance_truth_m"] == np.nanmin(c) < -0.05
    # the per-sample clearance is coal's distance to the obstacles present at that time
    p = load_problem(prob)
    robot = load_robot(p.robot_path)
    Q = np.asarray(d["trajectory"]["q"])
    for i in (int(np.nanargmin(c)), 20, len(c) - 1):
        specs = obstacles_at(p.world.obstacles, p.world.events, tc["t"][i])
        prims = [primitive_from_spec(s) for s in specs]
        ver = MotionVerifier(robot, np.zeros((2, 2, 2), bool), np.zeros(3), 1.0, prims, 0.5)
        dist = ver.geometry_distances(Q[i], need_map=np.zeros(len(ver.radius), bool))[1]
        assert abs(min(float(dist.min()), 0.5) - c[i]) < 1e-9
    # before the box appears the robot is clear of everything
    t = np.asarray(tc["t"])
    assert (c[t < 0.5] > 0).all()
