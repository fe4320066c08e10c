"""Benchmark of the TOPP-RA time parameterisation (not a timed unit test).

``run_timing_benchmark()`` times TOPP-RA (Pham & Pham 2018) on a synthetic
40-knot RobuTER/ULM path (≈ 12 m of arcs of varying curvature with the arm
moving) with all base and wheel constraints, for several gridpoint counts and
both backends (toppra's seidel solver, the NumPy reachability solver), and
compares the motion time with a simple lower bound.

``process_setup()`` measures, in a fresh Python process, what every new process pays
before its first plan: the imports of the planner (CPU seconds) and the set-up of the
trajectory NLP of each knot count (``timing_s.nlp_build``, CPU seconds), the robot's
kinematics being built before it as in a plan (the goal search builds them).
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np

from wbmp.planning.timing.path import build_path
from wbmp.planning.timing.topp import solve_reach, solve_toppra, time_parameterise
from wbmp.robot.diffdrive import arc_pose
from wbmp.robot.limits import RobotLimits


def benchmark_knots(K=40, seg=0.3):
    """Synthetic optimiser-like knots (K, 9): exact arcs, arm moving along."""
    q = np.zeros((K, 9))
    q[0, :3] = (0.5, 0.5, 0.2)
    for k in range(1, K):
        q[k, :3] = arc_pose(q[k - 1, :3], seg, 0.25 * np.sin(k / 4))
        q[k, 3:] = q[k - 1, 3:] + np.array([0.05, -0.03, 0.02, 0.0, 0.04, -0.01])
    return q


def motion_lower_bound(knots, limits: RobotLimits, path=None):
    """max(route length / v_max, |Δθ| total / ω_max, arm travel_j / speed_j), s.

    Route length is the base arc length of the geometric path (m).
    """
    path = path or build_path(knots)
    s = np.linspace(0.0, path.s_end, 20001)
    q = path.spline(s)
    route = np.sum(np.linalg.norm(np.diff(q[:, :2], axis=0), axis=1))
    turn = np.sum(np.abs(np.diff(q[:, 2])))
    arm = np.sum(np.abs(np.diff(q[:, 3:], axis=0)), axis=0) / np.array(limits.arm_speed)
    return float(max(route / limits.base_speed, turn / limits.base_yaw_rate, arm.max())), float(
        route
    )


def run_timing_benchmark(gridpoints=(100, 200, 500), repeats=7, half_track=0.28) -> dict:
    """Time TOPP-RA and report motion-time optimality.

    Parameters
    ----------
    gridpoints : sequence of int
        Gridpoint counts to time (uniform grids, one TOPP-RA solve each).
    repeats : int
        Repetitions; the median is reported.
    half_track : float
        l in m.

    Returns
    -------
    dict
        ``toppra_ms`` {N: median ms of constraint evaluation + TOPP-RA},
        ``duration_s`` {N: motion time}, ``reach_ms``, ``reach_duration_s`` (the same
        for the NumPy backend), ``default`` (gridpoints, ms incl.
        refinement, duration of :func:`time_parameterise`), ``lower_bound_s``,
        ``route_length_m``, ``ratio_to_lower_bound``.
    """
    limits = RobotLimits()
    knots = benchmark_knots()
    path = build_path(knots, half_track)
    out = {"knots": len(knots)}
    for key, solve in (("", solve_toppra), ("reach_", solve_reach)):
        out[f"{key or 'toppra_'}ms"], out[f"{key}duration_s"] = {}, {}
        for n in gridpoints:
            times = []
            for _ in range(repeats):
                ss = np.linspace(0.0, path.s_end, n)
                _, sd, _, el = solve(path, limits, half_track, n, gridpoints=ss)
                times.append(el)
            out[f"{key or 'toppra_'}ms"][int(n)] = 1e3 * float(np.median(times))
            out[f"{key}duration_s"][int(n)] = _duration(ss, sd)
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = time_parameterise(knots, limits, half_track)
        walls.append(time.perf_counter() - t0)
    lb, route = motion_lower_bound(knots, limits, path)
    out["default"] = {
        "gridpoints": res.gridpoints,
        "toppra_ms": 1e3 * res.toppra_time_s,
        "wall_ms": 1e3 * float(np.median(walls)),
        "duration_s": res.duration,
    }
    out["lower_bound_s"] = lb
    out["route_length_m"] = route
    out["ratio_to_lower_bound"] = res.duration / lb
    return out


#: the child of :func:`process_setup`: CPU seconds of the imports and of each NLP set-up
_SETUP_CHILD = """
import json, time
t0 = time.process_time()
import wbmp.planning.planner
from wbmp.planning.core.kin import planner_kinematics
from wbmp.planning.optimise.nlp import compiled_nlp
from wbmp.planning.seed.knots import KNOT_COUNTS
from wbmp.robot import load_robot
out = {"imports_cpu_s": time.process_time() - t0}
robot = load_robot()
planner_kinematics(robot)
out["nlp_build_cpu_s"] = {}
for n in KNOT_COUNTS:
    t = time.process_time()
    compiled_nlp(robot, n)
    out["nlp_build_cpu_s"][n] = time.process_time() - t
out["process_cpu_s"] = time.process_time()
print(json.dumps(out))
"""


def process_setup(python: str | None = None) -> dict:
    """What a new process pays before its first plan, measured in a fresh one (CPU s).

    Parameters
    ----------
    python : str, optional
        Interpreter to start (default: this one, with this process's environment).

    Returns
    -------
    dict
        ``imports_cpu_s``: importing :mod:`wbmp.planning.planner` (numpy, scipy, CasADi,
        pinocchio, coal, toppra, …); ``nlp_build_cpu_s`` {knots: s}: setting up each knot
        count's NLP from the compiled pieces (a plan reports the first one it uses as
        ``timing_s.nlp_build``); ``process_cpu_s``: the whole child process.
    """
    t0 = time.perf_counter()
    proc = subprocess.run(
        [python or sys.executable, "-c", _SETUP_CHILD],
        capture_output=True,
        text=True,
        check=True,
    )
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    out["nlp_build_cpu_s"] = {int(k): v for k, v in out["nlp_build_cpu_s"].items()}
    out["wall_s"] = time.perf_counter() - t0
    return out


def _duration(ss, sd):
    if sd is None:
        return float("nan")
    return float(np.sum(2.0 * np.diff(ss) / (sd[:-1] + sd[1:])))


if __name__ == "__main__":  # pragma: no cover
    print(json.dumps({**run_timing_benchmark(), "process": process_setup()}, indent=2))  # noqa: T201
