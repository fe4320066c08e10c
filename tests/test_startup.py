"""The process's start-up is booked apart from planning and from the optimiser's set-up."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from wbmp.planning.startup import process_age

ROOT = Path(__file__).resolve().parents[1]

_CHILD = """
import json, sys, time
t0, w0 = time.process_time(), time.perf_counter()
import wbmp.planning.planner as P
imports, imports_wall = time.process_time() - t0, time.perf_counter() - w0
from wbmp.problem import load_problem
problem = load_problem(sys.argv[1])
planner = P.Planner()
first, second = planner.plan(problem), planner.plan(problem)
timing = {"first": first.to_dict()["timing_s"], "second": second.to_dict()["timing_s"]}
print(json.dumps({"imports": imports, "imports_wall": imports_wall, **timing}))
"""


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_process_age_counts_wall_time_since_the_start():
    a = process_age()
    t = time.perf_counter()
    time.sleep(0.05)
    b = process_age()
    elapsed = time.perf_counter() - t
    assert a > 0.0
    # the start time is fixed: two readings differ by the wall time between them
    assert b - a == pytest.approx(elapsed, abs=0.015)


def test_first_plan_of_a_process_reports_its_start_up_once():
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run(
        [sys.executable, "-c", _CHILD, str(ROOT / "problems" / "open_room.yaml")],
        capture_output=True,
        text=True,
        check=True,
        env=env,
        cwd=ROOT,
    )
    rec = json.loads(out.stdout.strip().splitlines()[-1])
    first, second = rec["first"], rec["second"]
    # the imports came before the plan: its start-up holds them
    assert first["process_start_cpu"] >= rec["imports"]
    assert first["process_start"] >= rec["imports_wall"] - 0.02  # 10 ms ticks
    # none of it is planning time
    stages = ("map", "seed", "optimise", "time_parameterise", "verify", "goal")
    assert first["total"] >= sum(first[k] for k in stages) - 1e-6
    assert "process_start" not in second and "process_start_cpu" not in second
    assert "nlp_build" not in second  # the NLP was set up once
