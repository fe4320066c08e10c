"""Benchmark runner: every planner on every problem, one world per problem, one independent check.

For each problem the runner loads the robot, builds the world **once**
(:func:`wbmp.perception.build_world`; its time is reported as ``map_time_s``,
never as planning time; problems with the same map source share one world per
process, :class:`wbmp.planning.index.IndexedWorlds`) and hands the same
world to every planner. Each
planner object lives for the whole process; before its first timed call it
plans the first problem once untimed (warm-up: lazy CasADi builds, imports,
OMPL's first allocation). Every result then goes through the judge
(:func:`independent_check`, :mod:`wbmp.judge`), and a result counts as a
success only when the judge's verdict is ok (its status is ``solved`` and every
check passes).

Planners are looked up by name in :data:`PLANNERS` (``wbmp``, ``ompl``,
``ompl_rs``, ``sequential``); :func:`register_planner` adds more (a factory
``robot -> object with plan(problem, world=...) -> Solution``; a planner whose
``plan`` also takes ``index=`` gets the world's shared
:class:`~wbmp.planning.index.WorldIndex`). A planner given as ``(name, factory)`` is
used without registering.

Parallel and distributed runs go through :func:`wbmp.bench.executor.run_tasks`:
one task per problem, the unit of work being :func:`run_problem`
``(path, planner_names, repeat, warmup) -> list[dict]`` — a plain function of
picklable arguments returning plain records — in ``spawn`` processes
(``workers > 1``) or on Dask (``executor="dask"``, a LocalCluster or the
cluster at ``scheduler``). Each worker process loads the robot and its planners
once (and warms them up on its first problem). A task that fails gives
``status: error`` records for its problem; a task re-run because its worker
died has ``retried > 0`` in its records.
"""

from __future__ import annotations

import csv
import inspect
import json
import logging
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbmp.bench.baselines.sequential import SequentialPlanner
from wbmp.bench.executor import ExecutorOptions, run_tasks
from wbmp.bench.report import json_safe, machine_info, package_versions, summarise
from wbmp.errors import InputError, require
from wbmp.judge import JudgeContext, judge
from wbmp.planning import Planner
from wbmp.problem import load_problem
from wbmp.robot import load_robot

log = logging.getLogger("wbmp")

STAGES = ("goal", "seed", "optimise", "time_parameterise", "verify")
#: timed evaluations after planning (``timing_s.extra`` keys), left out of ``plan_time_s``
EVALUATIONS = ("truth_report", "execution_check", "unseen_report")


def _wbmp_factory(robot):
    return Planner(robot)


def _ompl_factory(robot):
    # lazy: needs OMPL, an optional extra
    from wbmp.bench.baselines.ompl_planner import OmplPlanner

    return OmplPlanner(robot)


def _ompl_rs_factory(robot):
    # lazy: needs OMPL, an optional extra
    from wbmp.bench.baselines.ompl_planner import OmplReedsSheppPlanner

    return OmplReedsSheppPlanner(robot)


def _sequential_factory(robot):
    return SequentialPlanner(robot)


#: planner name -> factory(robot) -> planner with ``plan(problem, world=world)``
PLANNERS = {
    "wbmp": _wbmp_factory,
    "ompl": _ompl_factory,
    "ompl_rs": _ompl_rs_factory,
    "sequential": _sequential_factory,
}
#: the planners a bench runs unless told otherwise
DEFAULT_PLANNERS = ("wbmp", "ompl", "ompl_rs", "sequential")
#: planner name -> optional module it needs (checked before any work starts)
REQUIRES = {
    "ompl": "ompl.geometric",
    "ompl_rs": "ompl.geometric",
    "sequential": "ompl.geometric",
}


def register_planner(name: str, factory) -> None:
    """Make ``factory(robot)`` available to :func:`run_bench` under ``name``."""
    PLANNERS[str(name)] = factory


def _resolve(planners):
    """[(name, factory)] from names or (name, factory) pairs."""
    out = []
    for p in planners:
        if isinstance(p, str):
            if p not in PLANNERS:
                raise InputError(
                    f"unknown planner {p!r}; expected one of {', '.join(PLANNERS)}",
                    field="planners",
                )
            if p in REQUIRES:
                require(REQUIRES[p])
            out.append((p, PLANNERS[p]))
        else:
            out.append((str(p[0]), p[1]))
    return out


def problem_files(paths) -> list[Path]:
    """Problem YAML files from files and folders (``*.yaml`` in a folder, sorted)."""
    out = []
    for p in paths:
        p = Path(p)
        if p.is_dir():
            out += sorted(p.glob("*.yaml"))
        elif p.exists():
            out.append(p)
        else:
            raise InputError("no such problem file or folder", file=str(p))
    return out


@dataclass
class BenchResults:
    """All records of one benchmark run.

    Attributes
    ----------
    records : list of dict
        One per (problem, planner, repeat); keys listed in :func:`run_problem`.
    planners : list of str
    problems : list of str
    machine, versions : dict
    wall_time_s : float
    workers : int
    executor : str
        ``serial``, ``process`` or ``dask``.
    """

    records: list
    planners: list
    problems: list
    machine: dict = field(default_factory=machine_info)
    versions: dict = field(default_factory=package_versions)
    wall_time_s: float = 0.0
    workers: int = 1
    executor: str = "serial"

    def for_planner(self, name: str) -> list:
        return [r for r in self.records if r["planner"] == name]

    def to_dict(self) -> dict:
        return {
            "machine": self.machine,
            "versions": self.versions,
            "planners": self.planners,
            "problems": self.problems,
            "wall_time_s": self.wall_time_s,
            "workers": self.workers,
            "executor": self.executor,
            "summary": summarise(self),
            "records": self.records,
        }

    def save_json(self, path) -> Path:
        path = Path(path)
        path.write_text(json.dumps(json_safe(self.to_dict()), indent=2, allow_nan=False))
        return path

    def save_csv(self, path) -> Path:
        cols = [k for k in self.records[0] if not isinstance(self.records[0][k], (dict, list))]
        cols += [f"stage_{s}_s" for s in STAGES]
        path = Path(path)
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            for r in self.records:
                st = r.get("stages") or {}
                w.writerow([r.get(c) for c in cols[: -len(STAGES)]] + [st.get(s) for s in STAGES])
        return path


def independent_check(problem, world, robot, solution, context=None):
    """The judge's :class:`~wbmp.judge.Verdict` on a solution, whatever planner produced it.

    :func:`wbmp.judge.judge` on ``solution.to_dict()``: code that shares nothing with
    the planner's verifier (closed-form and exact distances of the URDF collision
    geometry to the true primitives and to the map's cells, on the densely sampled
    timed motion; limits, wheel speeds, sideways slip, continuity, start, rest, goal).
    ``context`` (a :class:`~wbmp.judge.JudgeContext` for ``problem``) saves rebuilding
    the judge's map; ``world`` is lent to it only for a problem without primitives.
    """

    if context is None:
        context = JudgeContext(problem, robot, world=world)
    return judge(problem, solution.to_dict(), context=context)


def _judge_context(path, problem, robot, world):
    """The judge's context of one problem file, built once per process."""

    key = (str(path), id(robot))
    if key not in _CACHE["judges"]:
        _CACHE["judges"][key] = JudgeContext(problem, robot, world=world)
    return _CACHE["judges"][key]


# ----------------------------------------------------------------------------
_CACHE: dict = {"planners": {}, "warm": set(), "robots": {}, "worlds": None, "judges": {}}


def _world(problem, robot):
    """(world index, build time s): one world per map source per process, with the
    planners' shared index (:class:`wbmp.planning.index.WorldIndex`)."""
    from wbmp.planning.index import IndexedWorlds  # lazy: the planning stack

    if _CACHE["worlds"] is None:
        _CACHE["worlds"] = IndexedWorlds()
    t0 = time.perf_counter()
    index, _ = _CACHE["worlds"].get(problem, robot)
    # the planners' per-world index (costmap, contexts, verifier mesh), built once and
    # handed to each: per-map work, timed as the map's, as its SDF is
    index.prepare(robot, problem.options.clearance)
    map_time = time.perf_counter() - t0
    return index, map_time


def _robot(problem):
    key = str(problem.robot_path)
    if key not in _CACHE["robots"]:
        _CACHE["robots"][key] = load_robot(problem.robot_path)
    return _CACHE["robots"][key]


def _planner(name, factory, robot):
    key = (name, id(factory), id(robot))
    if key not in _CACHE["planners"]:
        _CACHE["planners"][key] = factory(robot)
    return _CACHE["planners"][key], key


def run_problem(path, planners=DEFAULT_PLANNERS, repeat: int = 1, warmup=True):
    """Run the planners on one problem file; list of records (one per planner × repeat).

    Record keys: ``problem``, ``file``, ``planner``, ``repeat``, ``status``,
    ``message``, ``claimed_success``, ``check_ok``, ``check_failures`` (list of
    str), ``success``, ``plan_time_s`` (wall time of the ``plan`` call less the post-planning
    evaluations :data:`EVALUATIONS`, which a robot without ground truth would not run),
    ``plan_wall_s`` (the whole call),
    ``reported_total_s``, ``stages`` (dict s), ``map_time_s``, ``judge_checks``, and
    the judge's figures (:data:`wbmp.judge.FIGURES`: ``motion_time_s``,
    ``min_clearance_m``, ``min_clearance_map_m``, ``min_clearance_truth_m``,
    ``tool_error_m``, ``lateral_slip_m``, ``limit_ratio``, ..., its CPU time as
    ``judge_cpu_s``), ``warnings`` (the solution's). ``success`` is the verdict's ``ok``.
    """

    problem = load_problem(path)
    robot = _robot(problem)
    index, map_time = _world(problem, robot)
    world = index.world
    ctx = _judge_context(path, problem, robot, world)
    out = []
    for name, factory in _resolve(planners):
        planner, key = _planner(name, factory, robot)
        takes_index = "index" in inspect.signature(planner.plan).parameters
        shared = {"index": index} if takes_index else {}
        if warmup and hasattr(planner, "prepare"):
            planner.prepare(problem)  # untimed: the NLP of each knot count, once per process
        if warmup and key not in _CACHE["warm"]:
            planner.plan(problem, world=world, **shared)  # untimed warm-up
            _CACHE["warm"].add(key)
        for k in range(int(repeat)):
            t0 = time.perf_counter()
            sol = planner.plan(problem, world=world, **shared)
            wall = time.perf_counter() - t0
            chk = independent_check(problem, world, robot, sol, ctx)
            ts = sol.timing_s
            # the post-planning evaluations (truth report, execution check) are not planning
            dt = wall - sum(float((ts.extra or {}).get(k, 0.0)) for k in EVALUATIONS)
            stages = {s: float(getattr(ts, s, 0.0) or 0.0) for s in STAGES if s != "goal"}
            stages["goal"] = float((ts.extra or {}).get("goal", 0.0))
            rec = {
                "problem": problem.name,
                "file": str(path),
                "planner": name,
                "repeat": k,
                "status": sol.status,
                "message": sol.message,
                "claimed_success": bool(sol.success),
                "check_ok": chk.ok,
                "check_failures": chk.lines(),
                "judge_checks": list(chk.checks),
                "success": bool(chk.ok),
                "warnings": list(sol.warnings),
                "plan_time_s": dt,
                "plan_wall_s": wall,
                "reported_total_s": float(ts.total or 0.0),
                "map_time_s": map_time,
                "stages": stages,
            }
            rec.update(chk.figures)
            rec["judge_cpu_s"] = rec.pop("cpu_s")
            out.append(rec)
            log.info("%s / %s: %s, check %s, %.3f s", problem.name, name, sol.status, chk.ok, dt)
    return out


def run_bench(
    paths,
    planners=DEFAULT_PLANNERS,
    repeat: int = 1,
    workers: int = 1,
    progress: bool = True,
    warmup: bool = True,
    executor=None,
    scheduler: str | None = None,
) -> BenchResults:
    """Run every planner on every problem and check every result.

    Parameters
    ----------
    paths : sequence of str or Path
        Problem files or folders of ``*.yaml``.
    planners : sequence of str or (name, factory)
    repeat : int
        Timed runs per (problem, planner).
    workers : int
        Processes (1: this process) or Dask LocalCluster workers.
    progress : bool
        Rich progress bar on stderr.
    warmup : bool
        One untimed plan per planner and process before timing.
    executor : str or ExecutorOptions, optional
        ``serial``, ``process`` or ``dask`` (:mod:`wbmp.bench.executor`); default
        ``process`` when ``workers > 1`` (``dask`` with a ``scheduler``), else serial.
        A problem whose task fails gets ``status: error`` records; the others go on.
    scheduler : str, optional
        Dask scheduler address (``tcp://HOST:PORT``); a LocalCluster when None.

    Returns
    -------
    BenchResults
    """
    files = problem_files(paths)
    specs = _resolve(planners)
    names = [n for n, _ in specs]
    t_all = time.perf_counter()
    records: list = []
    bar = _progress(progress)
    plain = progress and not bar.console.is_terminal  # no live bar: one line per problem

    def done(f, recs):
        if plain:
            st = ", ".join(f"{r['planner']} {'ok' if r['success'] else r['status']}" for r in recs)
            bar.console.print(f"{Path(f).stem}: {st}")

    opts = executor if isinstance(executor, ExecutorOptions) else None
    opts = opts or ExecutorOptions.from_flags(executor, workers, scheduler)

    for f in files:  # bad input stops the run before any work, naming the file
        load_problem(f)
    what = specs if opts.kind == "serial" else names  # factories only run in this process

    with bar:
        task = bar.add_task("bench", total=len(files))

        def on_done(o):
            recs = o.value if o.ok else error_records(files[o.index], names, o.error)
            for r in recs:
                r["retried"] = o.retried
            records.extend(recs)
            done(files[o.index], recs)
            bar.advance(task)

        run_tasks(run_problem, [(str(f), what, repeat, warmup) for f in files], opts, on_done)
    order = {str(f): i for i, f in enumerate(files)}
    records.sort(key=lambda r: (order.get(r["file"], 0), names.index(r["planner"]), r["repeat"]))
    seen = []
    for r in records:
        if r["problem"] not in seen:
            seen.append(r["problem"])
    return BenchResults(
        records=records,
        planners=names,
        problems=seen,
        wall_time_s=time.perf_counter() - t_all,
        workers=int(opts.workers),
        executor=opts.kind,
    )


def error_records(path, planners, error: str) -> list:
    """Records of a problem whose task failed (raised, or its worker died too often)."""
    keys = ("motion_time_s", "base_path_length_m", "arm_path_length_rad", "min_clearance_m")
    rec = {
        "problem": Path(path).stem,
        "file": str(path),
        "repeat": 0,
        "status": "error",
        "message": error,
        "claimed_success": False,
        "check_ok": False,
        "check_failures": [],
        "success": False,
        "warnings": [],
        "plan_time_s": float("nan"),
        "reported_total_s": float("nan"),
        "map_time_s": float("nan"),
        "stages": {},
        **dict.fromkeys(keys),
    }
    return [{**rec, "planner": name} for name in planners]


def _progress(enabled: bool):
    # lazy: rich loads only for terminal output
    from rich.console import Console

    # lazy: rich loads only for terminal output
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    return Progress(
        TextColumn("{task.description:<24}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        disable=not enabled,
        transient=False,
    )


def median(values) -> float:
    """Median of the finite values (nan when none)."""
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    return float(np.median(v)) if len(v) else float("nan")
