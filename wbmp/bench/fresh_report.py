"""Figures of a test split next to the dev split's (``wbmp bench --fresh``).

Static: per planner, success (solved and judged) and planning time (median, p95,
max over the successful runs, s). Changing (``wbmp run``): success (the goal reached,
or the expected outcome of a problem with ``expect``, and no contact), the first
plan's time (``first_plan_s``; absent from results written before it existed), the
replan latencies (median, p95, max, s) and the statuses.

The dev split's figures come from a results JSON given with ``--dev-results``
(written by ``wbmp bench -o`` / ``wbmp bench --dynamic -o``) or, without it, from
running the dev split (``problems/bench`` or ``problems/bench_dynamic``) now.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from wbmp.errors import InputError


def _stats(values) -> dict:
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    if not len(v):
        return {"median": None, "p95": None, "max": None}
    return {
        "median": float(np.median(v)),
        "p95": float(np.percentile(v, 95)),
        "max": float(v.max()),
    }


def static_figures(records) -> dict:
    """Planner name -> {problems, solved, success_rate, plan_time_s: {median, p95, max}}."""
    out = {}
    for name in dict.fromkeys(r["planner"] for r in records):
        rs = [r for r in records if r["planner"] == name]
        ok = [r for r in rs if r["success"]]
        out[name] = {
            "problems": len(rs),
            "solved": len(ok),
            "success_rate": len(ok) / len(rs) if rs else 0.0,
            "plan_time_s": _stats([r["plan_time_s"] for r in ok]),
        }
    return out


def dynamic_figures(records) -> dict:
    """{problems, plan_time_s (the first plan), succeeded, success_rate, contacts,
    replan_latency_s, statuses}."""
    n = len(records)
    ok = sum(bool(r["success"]) and not r["contact"] for r in records)
    lat = [x["latency_s"] for r in records for x in r["replans"]]
    statuses = {}
    for r in records:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    return {
        "problems": n,
        "plan_time_s": _stats([r.get("first_plan_s") for r in records]),
        "succeeded": ok,
        "success_rate": ok / n if n else 0.0,
        "contacts": sum(bool(r["contact"]) for r in records),
        "replans": len(lat),
        "replan_latency_s": _stats(lat),
        "statuses": statuses,
    }


def read_dev_results(path, dynamic: bool) -> list:
    """The records of a results JSON (``records`` of ``wbmp bench -o``, ``problems`` of
    ``wbmp bench --dynamic -o``)."""

    try:
        doc = json.loads(Path(path).read_text())
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read a results JSON ({exc})", file=str(path)) from None
    key = "problems" if dynamic else "records"
    if not isinstance(doc, dict) or not isinstance(doc.get(key), list):
        what = "wbmp bench --dynamic -o" if dynamic else "wbmp bench -o"
        raise InputError(f"expected the `{key}` list of a `{what}` JSON", file=str(path))
    return doc[key]


def _f(v, fmt=".2f"):
    return "n/a" if v is None else format(v, fmt)


def _time_cell(st) -> str:
    return f"{_f(st['median'])} / {_f(st['p95'])} / {_f(st['max'])}"


def static_table(test: dict, dev: dict | None, seed: int) -> str:
    """Rows: planner | test split success, time | dev split success, time."""
    lines = [
        f"{'planner':<11} | test split (seed {seed}): success, plan time median/p95/max s"
        " | dev split: success, plan time median/p95/max s"
    ]
    for name, t in test.items():
        d = (dev or {}).get(name)
        dev_txt = (
            "not run"
            if d is None
            else (
                f"{d['solved']}/{d['problems']} ({100 * d['success_rate']:.0f} %), "
                f"{_time_cell(d['plan_time_s'])}"
            )
        )
        lines.append(
            f"{name:<11} | {t['solved']}/{t['problems']} ({100 * t['success_rate']:.0f} %), "
            f"{_time_cell(t['plan_time_s'])} | {dev_txt}"
        )
    return "\n".join(lines)


def dynamic_table(test: dict, dev: dict | None, seed: int) -> str:
    """Rows: measure | test split | dev split."""

    def col(x):
        if x is None:
            return ("not run",) * 5
        return (
            f"{x['succeeded']}/{x['problems']} ({100 * x['success_rate']:.0f} %)",
            _time_cell(x["plan_time_s"]),
            f"{x['contacts']}",
            f"{x['replans']}: {_time_cell(x['replan_latency_s'])}",
            str(x["statuses"]),
        )

    t, d = col(test), col(dev)
    rows = (
        "success",
        "first plan median/p95/max s",
        "contacts",
        "replans: latency median/p95/max s",
        "statuses",
    )
    lines = [f"{'':<34} | test split (seed {seed}) | dev split"]
    lines += [f"{r:<34} | {a} | {b}" for r, a, b in zip(rows, t, d, strict=True)]
    return "\n".join(lines)
