"""Counts, not clocks: the same run gives the same motion on an idle and a loaded machine.

Every budget that decides a result is a count (lattice expansions, repair searches,
SCP rounds, IPOPT iterations, goal candidates, recovery tries); the wall clock only
reports. Each problem is planned twice, the second time beside a CPU hog (a
subprocess spinning for a bounded time), and the two results must be identical.
"""

from __future__ import annotations

import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from wbmp.planning.planner import plan
from wbmp.problem import load_problem
from wbmp.run import run

ROOT = Path(__file__).resolve().parents[1]
#: longest a hog spins, s (it is killed as soon as the run beside it ends)
HOG_S = 300


@contextmanager
def cpu_hog():
    """A process spinning on the CPU while inside (killed on leaving, at most HOG_S s)."""
    code = f"import time\nt = time.time() + {HOG_S}\nwhile time.time() < t: pass\n"
    hogs = [subprocess.Popen([sys.executable, "-c", code])]
    try:
        yield
    finally:
        for h in hogs:
            h.kill()
            h.wait()


def test_a_run_beside_a_cpu_hog_gives_the_same_motion():
    path = ROOT / "problems" / "dynamic" / "box_dropped.yaml"
    idle = run(path)
    with cpu_hog():
        loaded = run(path)
    assert idle.replans, "the box on the route must trigger a replan"
    assert loaded.status == idle.status
    assert [(r.t, r.status, r.action) for r in loaded.replans] == [
        (r.t, r.status, r.action) for r in idle.replans
    ]
    np.testing.assert_array_equal(loaded.trajectory.q, idle.trajectory.q)
    np.testing.assert_array_equal(loaded.trajectory.qd, idle.trajectory.qd)


def test_a_solve_beside_a_cpu_hog_gives_the_same_motion():
    # the time limit is a safety net checked between goal tries: a generous one never decides
    problem = load_problem(ROOT / "problems" / "open_room.yaml").with_options(time_limit=120.0)
    idle = plan(problem)
    with cpu_hog():
        loaded = plan(problem)
    assert idle.success and loaded.status == idle.status
    np.testing.assert_array_equal(loaded.trajectory.q, idle.trajectory.q)
