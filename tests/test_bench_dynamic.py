"""Dynamic benchmark problems: the box lands on the planned route and the problem stays
solvable with the box present from the start (checked here by an independent solve)."""

from __future__ import annotations

import numpy as np

from wbmp.bench.dynamic import AHEAD, _box_on_route, generate_dynamic_problem, summarise
from wbmp.planning import Planner
from wbmp.problem import Problem
from wbmp.solution import BaseCommand, Trajectory


def test_box_is_put_on_the_route_ahead_of_the_robot():
    t = np.arange(0, 6.0, 0.01)
    q = np.zeros((len(t), 9))
    q[:, 0] = 1.0 + 1.0 * t  # straight drive along x at 1 m/s
    z = np.zeros(len(t))
    traj = Trajectory(t, q, np.zeros_like(q), np.zeros_like(q), BaseCommand(z, z, z, z))
    rng = np.random.default_rng(0)
    for _ in range(20):
        box, t_event = _box_on_route(rng, traj)
        x, y = box["pose"][:2]
        assert abs(y) <= 0.15 + 1e-9  # on the route (lateral offset)
        x_robot = 1.0 + t_event
        assert x - x_robot >= AHEAD - 0.02 or t_event == 0.2  # far enough ahead to be seen
    z = z[:100]
    short = Trajectory(t[:100], q[:100], q[:100] * 0, q[:100] * 0, BaseCommand(z, z, z, z))
    assert _box_on_route(rng, short) is None


def test_generated_problem_is_feasible_with_the_change_from_the_start():
    planner = Planner()
    gp = generate_dynamic_problem(1, 0, ("wbmp",))
    assert gp is not None
    p = Problem.from_dict(gp.data)  # validates the events
    (ev,) = p.world.events
    assert ev.kind == "add" and ev.at > 0
    witness = p.with_world(obstacles=(*p.world.obstacles, ev.add), events=())
    sol = planner.plan(witness)
    assert sol.success
    assert sol.metrics.extra.get("min_clearance_truth_m", 1.0) > 0


def test_summary_counts_contacts_as_failures():
    rec = {
        "status": "solved",
        "success": True,
        "contact": False,
        "replans": [{"latency_s": 0.5}, {"latency_s": 1.5}],
        "fuse_s": [0.01, 0.03],
        "check_s": [0.001],
    }
    # the judge's verdict on a run with contact: not a success
    line = "collision_truth: t = 2.10 s, base_box 12.0 mm into dropped_box (...)"
    bad = dict(rec, success=False, contact=True, replans=[], judge_failures=[line])
    s = summarise([rec, bad])
    assert s["success_rate"] == 0.5 and s["contacts"] == 1
    assert s["judge_failures"] == {"collision_truth": 1}
    assert s["replan_latency_median_s"] == 1.0
    assert s["fuse_median_ms"] == 20.0


def test_a_run_is_judged_and_a_closed_door_is_a_safe_stop():
    from wbmp.bench.dynamic import run_dynamic_problem
    from wbmp.paths import problems_dir

    rec = run_dynamic_problem(problems_dir() / "dynamic" / "door_closes.yaml")
    assert rec["status"] == "unreachable_goal"
    assert not rec["success"] and rec["stopped_safely"] and not rec["contact"]
    assert "collision_truth" in rec["judge_checks"]
    assert [line.split(":")[0] for line in rec["judge_failures"]] == ["status"]
