"""Dynamic benchmark: generated problems whose scene changes, run with ``wbmp run``.

``wbmp bench generate --dynamic`` takes the generated rooms of
:mod:`wbmp.bench.generate`, has each one solved by *any* planner of the bench
(:func:`wbmp.bench.witness.witnessed`), and puts a box down on that solution's
base route while the robot drives (a ``world.events`` add, docs/design.md §3.2), far
enough ahead for the Kinect (≥ ``AHEAD`` m of route). A problem is kept only when
the same problem with the box present from the start is solved by some planner
and the judge accepts the solution — the witness. (``problems/bench_dynamic`` was
made before this rule, with wbmp as the only planner; the families of
:mod:`wbmp.bench.changes` are the planner-independent generators.)

``wbmp bench --dynamic`` runs each problem (:func:`wbmp.run.run`) and reports the
frame fusion time (incl. the SDF update), the time to check the rest of the motion,
the replan latencies, the success rate and the contacts with the true scene, every
run judged by :func:`wbmp.judge.judge` (the obstacles present at each sample time).
"""

from __future__ import annotations

import copy
import functools
import json
import logging
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from wbmp.bench.generate import GeneratedProblem, generate_problem
from wbmp.bench.runner import problem_files
from wbmp.bench.witness import WITNESS_PLANNERS, witnessed
from wbmp.judge import judge
from wbmp.problem import Problem
from wbmp.run import run

log = logging.getLogger("wbmp")

#: route length (m) kept between the robot at the event time and the box
AHEAD = 1.8
#: tries of box placements per room
TRIES = 4


def _problem(data):
    return Problem.from_dict(data)


def _box_on_route(rng, traj):
    """(box obstacle dict, event time s) on the planned base route, or None if too short."""
    xy = np.asarray(traj.q)[:, :2]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    L = float(s[-1])
    if L < AHEAD + 1.2:
        return None
    sb = float(rng.uniform(AHEAD + 0.4, max(AHEAD + 0.5, L - 0.9)))
    i = int(np.searchsorted(s, sb))
    d = xy[min(i + 1, len(xy) - 1)] - xy[max(i - 1, 0)]
    n = np.array([-d[1], d[0]]) / max(np.linalg.norm(d), 1e-9)
    p = xy[i] + n * rng.uniform(-0.15, 0.15)
    size = [
        float(rng.uniform(0.3, 0.5)),
        float(rng.uniform(0.3, 0.5)),
        float(rng.uniform(0.4, 0.8)),
    ]
    yaw = float(rng.uniform(-np.pi, np.pi))
    pose = [
        float(p[0]),
        float(p[1]),
        size[2] / 2,
        float(np.cos(yaw / 2)),
        0.0,
        0.0,
        float(np.sin(yaw / 2)),
    ]
    box = {
        "name": "dropped_box",
        "type": "box",
        "size": [round(v, 3) for v in size],
        "pose": [round(v, 4) for v in pose],
    }
    j = int(np.searchsorted(s, sb - AHEAD))
    t_event = round(max(float(traj.t[min(j, len(traj.t) - 1)]), 0.2), 2)
    return box, t_event


def generate_dynamic_problem(seed: int, index: int, planners=None, max_rooms: int = 5):
    """The dynamic problem number ``index`` of ``seed`` (deterministic), or None.

    Tries up to ``max_rooms`` generated rooms (``index * 100 + k``) and ``TRIES`` box
    placements in each; ``planners`` (names, default
    :data:`wbmp.bench.witness.WITNESS_PLANNERS`) are asked for the route and the
    witness. Returns a :class:`GeneratedProblem` whose ``info`` holds the witness
    (planner and CPU time of the solve with the box present from the start).
    """

    planners = tuple(planners or WITNESS_PLANNERS)
    rng = np.random.default_rng([int(seed), int(index), 7])
    for k in range(max_rooms):
        gp = generate_problem(seed, index * 100 + k)
        data = copy.deepcopy(gp.data)
        data["name"] = f"dyn_{seed}_{index:03d}"
        data["world"].setdefault("sensing", {})["rate"] = 5.0
        first = witnessed(_problem(data), planners)
        if not first.ok:
            log.info("%s: room %s solved by no planner (%s)", data["name"], gp.name, first.tried)
            continue
        for _ in range(TRIES):
            placed = _box_on_route(rng, first.trajectory)
            if placed is None:
                break
            box, t_event = placed
            twin = copy.deepcopy(data)
            twin["world"]["obstacles"] = [*twin["world"]["obstacles"], box]
            w = witnessed(_problem(twin), planners)
            if not w.ok:
                continue
            data["world"]["events"] = [{"at": t_event, "add": box}]
            header = (
                f"# Generated dynamic problem (seed {seed}, index {index}): room "
                f"{gp.name}; at t = {t_event} s a box is put down on the base route of "
                f"{first.planner}'s solution.\n"
                f"# Witness: with the box present from the start {w.planner} solves it "
                f"(judged; {w.cpu_s:.1f} s CPU).\n"
            )
            info = {"witness": w.planner, "room": gp.name, "event_time_s": t_event}
            return GeneratedProblem(data["name"], data, header, gp.approach, gp.kind, info)
    return None


def generate_dynamic_problems(n: int, seed: int, progress=None, planners=None) -> list:
    """``n`` dynamic problems of ``seed`` (indices 0, 1, ... skipping rooms without one)."""
    out, index = [], 0
    while len(out) < n and index < 3 * n + 10:
        gp = generate_dynamic_problem(seed, index, planners)
        index += 1
        if gp is not None:
            out.append(gp)
            if progress is not None:
                progress(len(out), n, gp.name)
        elif progress is not None:
            progress(len(out), n, f"index {index - 1}: no witnessed problem (dropped)")
    return out


def run_dynamic_problem(path, look: bool = False, take_over: bool = False) -> dict:
    """Run one problem file and judge the run; plain data for the report (one worker's job).

    ``look``: the run's look-ahead rule (``wbmp run --look``, :mod:`wbmp.run.lookahead`);
    ``take_over``: replans take over at speed (``wbmp run --take-over``, docs/take-over.md).

    ``success`` is the judge's verdict (:func:`wbmp.judge.judge` on the ``run.json``
    document: the stitched motion against the obstacles present at each sample time,
    limits, continuity, rest, goal); ``stopped_safely`` a run that ended
    ``unreachable_goal`` whose motion passed every check (the right outcome when the
    way to the goal closes); ``contact`` a collision the judge found.
    """

    t0 = time.perf_counter()
    r = run(Path(path), look=look, take_over=take_over)
    wall = time.perf_counter() - t0
    sensed = r.sensing or {}
    verdict = judge(r.problem, json.loads(r.to_json()))
    clear = verdict.figures.get("min_clearance_truth_m")
    expect = getattr(r.problem, "expect", None)  # e.g. a door that closes: unreachable_goal
    return {
        "problem": r.problem.name,
        "file": str(path),
        "status": r.status,
        "expected_status": expect,
        # an expected outcome (a door that closes: unreachable_goal) succeeds when reached safely
        "success": bool(verdict.ok)
        if expect is None
        else bool(verdict.safe and r.status == expect),
        "stopped_safely": bool(verdict.safe and r.status == "unreachable_goal"),
        "judge_failures": verdict.lines(),
        "judge_checks": list(verdict.checks),
        "judge_cpu_s": verdict.figures.get("cpu_s"),
        "min_true_clearance_m": float("inf") if clear is None else float(clear),
        "contact": any(v.check.startswith("collision") for v in verdict.violations),
        "replans": [x.to_dict() for x in r.replans],
        "fuse_s": [x["fuse_s"] for x in r.timings],
        "check_s": [x["check_s"] for x in r.timings],
        "motion_time_s": float(r.trajectory.duration),
        # the first plan's motion: what the run would take if nothing changed or was unseen
        "first_motion_time_s": float(r.first.trajectory.duration) if r.first.success else None,
        "first_plan_s": float(r.first.timing_s.total or 0.0),
        "look": bool(look),
        "take_over": bool(take_over),
        "looks": int(sensed.get("looks", 0)),
        "unseen_entered_m3": sensed.get("unseen_entered_m3"),
        "unseen_blind_entered_m3": sensed.get("unseen_blind_entered_m3"),
        "unseen_presumed_m3": sensed.get("unseen_presumed_m3"),
        "wall_s": wall,
    }


def run_dynamic_bench(
    paths, workers: int = 1, progress=None, look: bool = False, take_over: bool = False
) -> dict:
    """Run every problem file (``*.yaml`` in folders) and summarise (see the module docstring);
    ``look``: with the run's look-ahead rule; ``take_over``: replans take over at speed."""

    files = problem_files(paths)
    records = []
    one = functools.partial(run_dynamic_problem, look=look, take_over=take_over)
    if workers <= 1:
        for f in files:
            records.append(one(f))
            if progress is not None:
                progress(records[-1])
    else:
        with ProcessPoolExecutor(max_workers=workers) as ex:
            for rec in ex.map(one, files):
                records.append(rec)
                if progress is not None:
                    progress(rec)
    return {"summary": summarise(records), "problems": records}


def _pct(values, q) -> float | None:
    return float(np.percentile(values, q)) if len(values) else None


def summarise(records) -> dict:
    """Medians / p95 of the timings, success rate, contacts."""
    fuse = [v for r in records for v in r["fuse_s"]]
    check = [v for r in records for v in r["check_s"]]
    lat = [x["latency_s"] for r in records for x in r["replans"]]
    n = len(records)
    statuses = sorted({r["status"] for r in records})
    both = [r for r in records if r.get("first_motion_time_s") and r["success"]]
    return {
        "problems": n,
        "success_rate": sum(r["success"] for r in records) / n if n else 0.0,
        "stopped_safely": sum(r.get("stopped_safely", False) for r in records),
        "contacts": sum(r["contact"] for r in records),
        "judge_failures": _failures(records),
        "frames": len(fuse),
        "fuse_median_ms": None if not fuse else 1e3 * _pct(fuse, 50),
        "fuse_p95_ms": None if not fuse else 1e3 * _pct(fuse, 95),
        "check_median_ms": None if not check else 1e3 * _pct(check, 50),
        "check_p95_ms": None if not check else 1e3 * _pct(check, 95),
        "replans": len(lat),
        "took_over_at_speed": sum(
            x.get("action") == "took_over_at_speed" for r in records for x in r["replans"]
        ),
        "replan_latency_median_s": _pct(lat, 50),
        "replan_latency_p95_s": _pct(lat, 95),
        "replan_stages_median_s": _stage_medians(records),
        "replan_steps": _steps(records),
        "statuses": {s: sum(r["status"] == s for r in records) for s in statuses},
        # the runs that succeeded: their motion time against their first plan's
        "motion_time_median_s": _pct([r["motion_time_s"] for r in both], 50),
        "first_motion_time_median_s": _pct([r["first_motion_time_s"] for r in both], 50),
        "motion_over_first_median": _pct(
            [r["motion_time_s"] / r["first_motion_time_s"] for r in both], 50
        ),
        "looks": sum(r.get("looks", 0) for r in records),
        "unseen_entered_m3": sum(r.get("unseen_entered_m3") or 0.0 for r in records),
        "unseen_blind_entered_m3": sum(r.get("unseen_blind_entered_m3") or 0.0 for r in records),
    }


def _failures(records) -> dict:
    """How many runs failed each of the judge's checks (``judge_failures`` lines)."""
    out = {}
    for r in records:
        for check in sorted({line.split(":")[0] for line in r.get("judge_failures", [])}):
            out[check] = out.get(check, 0) + 1
    return dict(sorted(out.items()))


def _stage_medians(records) -> dict:
    """Median seconds of each stage of a replan (``replans[].stages_s``) over all replans."""
    rows = [x.get("stages_s", {}) for r in records for x in r["replans"]]
    keys = [k for k in rows[0]] if rows else []
    return {k: float(np.median([row.get(k, 0.0) for row in rows])) for k in keys}


def _steps(records) -> dict:
    """How many replans each warm-start step answered (``warm_start``)."""
    out = {}
    for r in records:
        for x in r["replans"]:
            k = x.get("warm_start") or "none"
            out[k] = out.get(k, 0) + 1
    return dict(sorted(out.items()))


def summary_text(s: dict) -> str:
    """The report printed by ``wbmp bench --dynamic``."""

    def f(v, fmt):
        return "n/a" if v is None else format(v, fmt)

    return "\n".join(
        [
            f"dynamic benchmark: {s['problems']} problems, {s['frames']} Kinect frames, "
            f"{s['replans']} replans ({s.get('took_over_at_speed', 0)} took over at speed)",
            f"  fuse 640x480 frame + SDF update  median {f(s['fuse_median_ms'], '.1f')} ms, "
            f"p95 {f(s['fuse_p95_ms'], '.1f')} ms (target median <= 30 ms)",
            f"  check rest of motion             median {f(s['check_median_ms'], '.2f')} ms, "
            f"p95 {f(s['check_p95_ms'], '.2f')} ms (target <= 10 ms)",
            f"  replan latency                   median "
            f"{f(s['replan_latency_median_s'], '.2f')} s, "
            f"p95 {f(s['replan_latency_p95_s'], '.2f')} s (targets 0.3 s / 1 s)",
            f"  success {100 * s['success_rate']:.0f} % (judged by wbmp verify: goal reached, "
            "no contact, every limit; target >= 95 %), "
            f"contacts with the true scene: {s['contacts']}, "
            f"stopped safely (unreachable_goal): {s.get('stopped_safely', 0)}",
            f"  judge failures (runs per check): {s.get('judge_failures', {})}",
            f"  statuses: {s['statuses']}",
            "  replan stages (median s): "
            + ", ".join(f"{k} {v:.3f}" for k, v in s.get("replan_stages_median_s", {}).items()),
            f"  replans answered by: {s.get('replan_steps', {})}",
            "  motion time of the successful runs: median "
            f"{f(s.get('motion_time_median_s'), '.2f')} s against their first plans' "
            f"{f(s.get('first_motion_time_median_s'), '.2f')} s "
            f"(median ratio {f(s.get('motion_over_first_median'), '.2f')}); "
            f"looks {s.get('looks', 0)}",
            f"  unseen space entered: {f(s.get('unseen_entered_m3'), '.3f')} m³ a sensor could "
            f"have observed, {f(s.get('unseen_blind_entered_m3'), '.3f')} m³ no sensor can",
        ]
    )
