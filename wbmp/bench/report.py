"""Figures and tables of a benchmark run, computed from the checked records only.

Definitions (all per planner):

* success rate = records whose status is ``solved`` **and** whose independent
  check passed, over all records;
* planning time (median / p95 / max) over **all** records (the time spent to
  get an answer, failures included), wall time of the ``plan`` call, world
  building excluded; per-stage medians likewise, ``other`` being the time
  outside the named stages (context, costmap, verifier set-up);
* motion time, base route length, arm path length, min clearance and tool
  error: medians over the successful records, as measured by the independent
  check (never as claimed by the planner);
* ratios against wbmp, problem by problem: for each problem that both wbmp and
  the other planner solved (at least one successful repeat each), the ratio
  wbmp / other of the medians over the successful repeats; the table gives
  the median of these per-problem ratios and how many problems entered it.
"""

from __future__ import annotations

import math
import os
import platform
from importlib import metadata

import numpy as np

STAGES = ("goal", "seed", "optimise", "time_parameterise", "verify")


def machine_info() -> dict:
    """Platform, CPU count and model, Python version."""
    model = ""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        model = platform.processor()
    return {
        "platform": platform.platform(),
        "cpu_count": os.cpu_count(),
        "cpu_model": model,
        "python": platform.python_version(),
        "hostname": platform.node(),
    }


def package_versions() -> dict:
    """Versions of the packages the planners depend on (None when absent)."""

    out = {}
    for name in ("casadi", "pin", "coal", "numpy", "toppra", "osqp", "ompl", "wbmp"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def json_safe(obj):
    """Plain JSON data: numpy scalars to Python, non-finite floats to None."""
    if isinstance(obj, dict):
        return {str(k): json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer, int)):
        return int(obj)
    if isinstance(obj, (np.floating, float)):
        return float(obj) if math.isfinite(obj) else None
    return obj


def _stats(values) -> dict:
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    if not len(v):
        return {"median": None, "p95": None, "max": None, "n": 0}
    return {
        "median": float(np.median(v)),
        "p95": float(np.percentile(v, 95)),
        "max": float(v.max()),
        "n": len(v),
    }


def _med(values):
    return _stats(values)["median"]


def planner_summary(records) -> dict:
    """Figures of one planner's records (see the module docstring)."""
    ok = [r for r in records if r["success"]]
    out = {
        "runs": len(records),
        "successes": len(ok),
        "success_rate": len(ok) / len(records) if records else None,
        "claimed_but_failed_check": sum(
            r["claimed_success"] and not r["check_ok"] for r in records
        ),
        "plan_time_s": _stats([r["plan_time_s"] for r in records]),
        "stages_s": {s: _med([r["stages"].get(s) for r in records]) for s in STAGES},
        "other_s": _med([r["plan_time_s"] - sum(r["stages"].values()) for r in records]),
    }
    for key in (
        "motion_time_s",
        "base_path_length_m",
        "arm_path_length_rad",
        "min_clearance_m",
        "tool_error_m",
        "orientation_error_rad",
    ):
        out[key] = _med([r[key] for r in ok])
    return out


def per_problem_ratios(results, other: str, key: str, ref: str = "wbmp") -> list:
    """[(problem, ref/other)] of the medians of ``key`` over successful repeats, both solved."""
    out = []
    for prob in results.problems:
        a = [
            r[key]
            for r in results.records
            if r["problem"] == prob and r["planner"] == ref and r["success"]
        ]
        b = [
            r[key]
            for r in results.records
            if r["problem"] == prob and r["planner"] == other and r["success"]
        ]
        if a and b:
            mb = float(np.median(b))
            if mb > 0:
                out.append((prob, float(np.median(a)) / mb))
    return out


def summarise(results) -> dict:
    """{"planners": {name: summary}, "ratios": {other: {...}}} of a :class:`BenchResults`."""
    summ = {n: planner_summary(results.for_planner(n)) for n in results.planners}
    ratios = {}
    if "wbmp" in results.planners:
        for other in results.planners:
            if other == "wbmp":
                continue
            pt = per_problem_ratios(results, other, "plan_time_s")
            mt = per_problem_ratios(results, other, "motion_time_s")
            ratios[other] = {
                "plan_time_ratio": _med([v for _, v in pt]),
                "motion_time_ratio": _med([v for _, v in mt]),
                "n_problems": len(pt),
                "per_problem_plan_time": dict(pt),
                "per_problem_motion_time": dict(mt),
            }
    return {"planners": summ, "ratios": ratios}


def _f(x, fmt="{:.3f}", scale=1.0):
    return "–" if x is None else fmt.format(x * scale)


def render_tables(results, console=None) -> None:
    """Print the summary, stage and ratio tables with rich (stdout by default)."""
    # lazy: rich loads only for terminal output
    from rich.console import Console

    # lazy: rich loads only for terminal output
    from rich.table import Table

    console = console or Console()
    s = summarise(results)
    t = Table(
        title=f"wbmp bench: {len(results.problems)} problems, wall {results.wall_time_s:.1f} s"
    )
    for c in (
        "planner",
        "success",
        "plan med s",
        "p95 s",
        "max s",
        "motion s",
        "base m",
        "arm rad",
        "min clr mm",
        "tool err mm",
        "bad claims",
    ):
        t.add_column(c, justify="right" if c != "planner" else "left")
    for name, p in s["planners"].items():
        pt = p["plan_time_s"]
        t.add_row(
            name,
            f"{p['successes']}/{p['runs']} ({100 * (p['success_rate'] or 0):.0f} %)",
            _f(pt["median"]),
            _f(pt["p95"]),
            _f(pt["max"]),
            _f(p["motion_time_s"], "{:.2f}"),
            _f(p["base_path_length_m"], "{:.2f}"),
            _f(p["arm_path_length_rad"], "{:.2f}"),
            _f(p["min_clearance_m"], "{:.0f}", 1000),
            _f(p["tool_error_m"], "{:.2f}", 1000),
            str(p["claimed_but_failed_check"]),
        )
    console.print(t)
    st = Table(title="median planning time per stage, s")
    st.add_column("planner")
    for c in (*STAGES, "other"):
        st.add_column(c, justify="right")
    for name, p in s["planners"].items():
        st.add_row(name, *[_f(p["stages_s"][c]) for c in STAGES], _f(p["other_s"]))
    console.print(st)
    if s["ratios"]:
        rt = Table(title="wbmp / other, median of per-problem ratios (problems both solved)")
        for c in ("other", "planning time", "motion time", "problems"):
            rt.add_column(c, justify="right" if c != "other" else "left")
        for other, r in s["ratios"].items():
            rt.add_row(
                other,
                _f(r["plan_time_ratio"], "{:.2f}"),
                _f(r["motion_time_ratio"], "{:.2f}"),
                str(r["n_problems"]),
            )
        console.print(rt)
    fails = [r for r in results.records if not r["success"]]
    if fails:
        ft = Table(title="failures")
        for c in ("problem", "planner", "status", "why"):
            ft.add_column(c)
        for r in fails:
            why = "; ".join(r["check_failures"]) if r["status"] == "solved" else r["message"]
            ft.add_row(r["problem"], r["planner"], r["status"], why[:100])
        console.print(ft)
