"""Benchmark runner: every planner on every problem, one world per problem, one independent check.

For each problem the runner loads the robot, builds the world **once**
(:func:`wbmp.perception.build_world`; its time is reported as ``map_time_s``,
never as planning time; problems with the same map source share one world per
process, :class:`wbmp.perception.world_cache.WorldCache`) and hands the same
world to every planner. Each
planner object lives for the whole process; before its first timed call it
plans the first problem once untimed (warm-up: lazy CasADi builds, imports,
OMPL's first allocation). Every result then goes through
:func:`independent_check`, and a result counts as a success only if its status
is ``solved`` **and** the check passes.

Planners are looked up by name in :data:`PLANNERS` (``wbmp``, ``ompl``,
``sequential``); :func:`register_planner` adds more (a factory
``robot -> object with plan(problem, world=...) -> Solution``). A planner
given as ``(name, factory)`` is used without registering.

Parallel runs (``workers > 1``): one task per problem in a
``ProcessPoolExecutor`` with the ``spawn`` context; each worker process loads
the robot and its planners once (and warms them up on its first problem).

Fanning out over a cluster needs no change in the planners: the unit of work
is :func:`run_problem` ``(path, planner_names, repeat) -> list[dict]`` — a
plain function of picklable arguments returning plain records. With Dask,
``client.map(run_problem, paths, planners=..., repeat=...)`` then
``client.gather``; with Ray, ``ray.remote(run_problem).remote(path, ...)`` per
problem (or per (problem, planner) pair, passing a one-name tuple) and
``ray.get``. The records are merged into :class:`BenchResults` exactly as here
(``BenchResults(records=..., machine=machine_info(), ...)``). Workers must each
warm up (the first task per worker is slower) — run one warm-up task per worker,
or give each task several problems.
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
import multiprocessing as mp
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbmp.bench.report import machine_info, package_versions

log = logging.getLogger("wbmp")

STAGES = ("goal", "seed", "optimise", "time_parameterise", "verify")


def _wbmp_factory(robot):
    from wbmp.planning import Planner

    return Planner(robot)


def _ompl_factory(robot):
    from wbmp.bench.baselines.ompl_planner import OmplPlanner

    return OmplPlanner(robot)


def _sequential_factory(robot):
    from wbmp.bench.baselines.sequential import SequentialPlanner

    return SequentialPlanner(robot)


#: planner name -> factory(robot) -> planner with ``plan(problem, world=world)``
PLANNERS = {"wbmp": _wbmp_factory, "ompl": _ompl_factory, "sequential": _sequential_factory}
#: planner name -> optional module it needs (checked before any work starts)
REQUIRES = {"ompl": "ompl.geometric", "sequential": "ompl.geometric"}


def register_planner(name: str, factory) -> None:
    """Make ``factory(robot)`` available to :func:`run_bench` under ``name``."""
    PLANNERS[str(name)] = factory


def _resolve(planners):
    """[(name, factory)] from names or (name, factory) pairs."""
    out = []
    for p in planners:
        if isinstance(p, str):
            if p not in PLANNERS:
                from wbmp.errors import InputError

                raise InputError(
                    f"unknown planner {p!r}; expected one of {', '.join(PLANNERS)}",
                    field="planners",
                )
            if p in REQUIRES:
                from wbmp.errors import require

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
            from wbmp.errors import InputError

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
    """

    records: list
    planners: list
    problems: list
    machine: dict = field(default_factory=machine_info)
    versions: dict = field(default_factory=package_versions)
    wall_time_s: float = 0.0
    workers: int = 1

    def for_planner(self, name: str) -> list:
        return [r for r in self.records if r["planner"] == name]

    def to_dict(self) -> dict:
        from wbmp.bench.report import summarise

        return {
            "machine": self.machine,
            "versions": self.versions,
            "planners": self.planners,
            "problems": self.problems,
            "wall_time_s": self.wall_time_s,
            "workers": self.workers,
            "summary": summarise(self),
            "records": self.records,
        }

    def save_json(self, path) -> Path:
        import json

        from wbmp.bench.report import json_safe

        path = Path(path)
        path.write_text(json.dumps(json_safe(self.to_dict()), indent=2, allow_nan=False))
        return path

    def save_csv(self, path) -> Path:
        import csv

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


@dataclass(frozen=True)
class CheckResult:
    """Outcome of :func:`independent_check`.

    Attributes
    ----------
    ok : bool
        Every check passed (False for any result not claiming ``solved``).
    failures : tuple of str
        What failed, in words.
    figures : dict
        Measured figures (m, rad, s; None when not measurable).
    """

    ok: bool
    failures: tuple
    figures: dict


#: tolerances of the independent check
SLIP_MAX_M = 0.01
LATERAL_SPEED_MAX = 0.05
LIMIT_SLACK = 1.05
START_TOL = 1e-3


def independent_check(problem, world, robot, solution, verifier=None) -> CheckResult:
    """Check a solution's trajectory on its own, whatever planner produced it.

    Re-runs :class:`wbmp.planning.verify.coal_check.MotionVerifier` (a fresh one, unless
    given) on the trajectory samples against the map **and** the ground-truth
    primitives; checks the start, joint position limits, speed limits (forward,
    yaw, wheel rim, arm; 5 % slack), the base's sideways slip
    (∫|−sinθ ẋ + cosθ ẏ| dt ≤ 1 cm and max lateral speed ≤ 5 cm/s), the tool
    position error ≤ max(position_tolerance, 1 mm) by pinocchio FK
    (``robot.tool_pose``) and the orientation error when the goal has one.
    """
    from wbmp.perception.world import sdf_mask
    from wbmp.planning.outputs import motion_metrics
    from wbmp.planning.planner import start_configuration
    from wbmp.planning.verify.coal_check import MotionVerifier
    from wbmp.robot.diffdrive import lateral_speed
    from wbmp.transforms import quat_wxyz_to_matrix, rotation_angle

    keys = (
        "motion_time_s",
        "base_path_length_m",
        "arm_path_length_rad",
        "min_clearance_m",
        "min_clearance_truth_m",
        "tool_error_m",
        "orientation_error_rad",
        "lateral_slip_m",
        "max_lateral_speed_mps",
        "limit_ratio",
    )
    fig = dict.fromkeys(keys)
    if solution.status != "solved":
        return CheckResult(False, (f"status {solution.status}",), fig)
    tr = solution.trajectory
    t, q, qd = np.asarray(tr.t, float), np.asarray(tr.q, float), np.asarray(tr.qd, float)
    if len(q) < 1 or len(t) != len(q) or len(qd) != len(q):
        return CheckResult(False, ("no trajectory",), fig)
    bad = []
    missed = solution.metrics.extra.get("map_missed_obstacle_m")
    if missed:  # the planner's own after-planning report (wbmp.planning.verify.truth)
        bad.append(f"the map missed a true obstacle ({missed * 1000:.0f} mm)")
    q0 = start_configuration(problem, robot)
    if np.abs(q[0] - q0).max() > START_TOL:
        bad.append(f"trajectory does not start at the start ({np.abs(q[0] - q0).max():.4f})")
    m = motion_metrics(t, q, qd)
    fig.update({k: m[k] for k in ("motion_time_s", "base_path_length_m", "arm_path_length_rad")})
    if not (
        np.all(q[:, 3:] >= robot.lower[3:] - 1e-6) and np.all(q[:, 3:] <= robot.upper[3:] + 1e-6)
    ):
        bad.append("joint position limits violated")
    lim = problem.options.limits.apply(robot.limits)
    v = np.cos(q[:, 2]) * qd[:, 0] + np.sin(q[:, 2]) * qd[:, 1]
    w = qd[:, 2]
    ratios = [
        np.abs(v).max() / lim.base_speed,
        np.abs(w).max() / lim.base_yaw_rate,
        (np.abs(v) + robot.half_track * np.abs(w)).max() / lim.wheel_rim_speed,
        (np.abs(qd[:, 3:]) / np.asarray(lim.arm_speed)).max(),
    ]
    fig["limit_ratio"] = float(max(ratios))
    if fig["limit_ratio"] > LIMIT_SLACK:
        bad.append(f"speed limits exceeded ({fig['limit_ratio']:.2f} x)")
    lat = np.abs(lateral_speed(q, qd))
    slip = float(np.sum(0.5 * (lat[1:] + lat[:-1]) * np.diff(t))) if len(t) > 1 else 0.0
    fig["lateral_slip_m"], fig["max_lateral_speed_mps"] = slip, float(lat.max())
    if slip > SLIP_MAX_M or lat.max() > LATERAL_SPEED_MAX:
        bad.append(f"base slips sideways ({slip:.3f} m, {lat.max():.3f} m/s)")
    if verifier is None:
        mask = sdf_mask(world.grid, world.unknown_as)
        verifier = MotionVerifier(
            robot, mask, world.grid.origin, world.grid.resolution, world.primitives
        )
    rep = verifier.verify(q, max_step=0.02)
    fig["min_clearance_m"] = rep.min_clearance
    fig["min_clearance_truth_m"] = rep.min_clearance_truth
    if not rep.ok:
        bad.append(f"collision: {rep.message}")
    ee = problem.goal.end_effector
    T = robot.tool_pose(q[-1])
    if ee is not None:
        err = float(np.linalg.norm(T[:3, 3] - np.asarray(ee.position, float)))
        fig["tool_error_m"] = err
        if err > max(float(ee.position_tolerance), 1e-3):
            bad.append(f"tool position error {err * 1000:.1f} mm")
        if ee.orientation is not None:
            ori = float(rotation_angle(quat_wxyz_to_matrix(ee.orientation), T[:3, :3]))
            fig["orientation_error_rad"] = ori
            if ori > float(ee.orientation_tolerance):
                bad.append(f"tool orientation error {ori:.3f} rad")
    gb = problem.goal.base
    if gb is not None:
        if np.hypot(q[-1, 0] - gb[0], q[-1, 1] - gb[1]) > 0.02:
            bad.append("final base position off the goal base")
        if gb[2] is not None and abs(np.angle(np.exp(1j * (q[-1, 2] - gb[2])))) > 0.05:
            bad.append("final base heading off the goal base")
    return CheckResult(not bad, tuple(bad), fig)


# ----------------------------------------------------------------------------
_CACHE: dict = {"planners": {}, "warm": set(), "robots": {}, "worlds": None}


def _world(problem, robot):
    """(world, build time s, the runner's verifier): one world per map source per process."""
    from wbmp.perception.world_cache import WorldCache

    if _CACHE["worlds"] is None:
        _CACHE["worlds"] = WorldCache()
    t0 = time.perf_counter()
    world, _ = _CACHE["worlds"].get(problem, robot)
    map_time = time.perf_counter() - t0
    if "_bench_verifier" not in world.__dict__:
        from wbmp.perception.world import sdf_mask
        from wbmp.planning.verify.coal_check import MotionVerifier

        world._bench_verifier = MotionVerifier(  # the runner's own, shared by its checks
            robot,
            sdf_mask(world.grid, world.unknown_as),
            world.grid.origin,
            world.grid.resolution,
            world.primitives,
        )
    return world, map_time, world._bench_verifier


def _robot(problem):
    from wbmp.robot import load_robot

    key = str(problem.robot_path)
    if key not in _CACHE["robots"]:
        _CACHE["robots"][key] = load_robot(problem.robot_path)
    return _CACHE["robots"][key]


def _planner(name, factory, robot):
    key = (name, id(factory), id(robot))
    if key not in _CACHE["planners"]:
        _CACHE["planners"][key] = factory(robot)
    return _CACHE["planners"][key], key


def run_problem(path, planners=("wbmp", "ompl", "sequential"), repeat: int = 1, warmup=True):
    """Run the planners on one problem file; list of records (one per planner × repeat).

    Record keys: ``problem``, ``file``, ``planner``, ``repeat``, ``status``,
    ``message``, ``claimed_success``, ``check_ok``, ``check_failures`` (list of
    str), ``success``, ``plan_time_s`` (wall time of the ``plan`` call),
    ``reported_total_s``, ``stages`` (dict s), ``map_time_s``, and the
    independent check's figures (``motion_time_s``, ``base_path_length_m``,
    ``arm_path_length_rad``, ``min_clearance_m``, ``tool_error_m``,
    ``orientation_error_rad``, ``lateral_slip_m``, ``max_lateral_speed_mps``).
    """
    from wbmp.problem import load_problem

    problem = load_problem(path)
    robot = _robot(problem)
    world, map_time, verifier = _world(problem, robot)
    out = []
    for name, factory in _resolve(planners):
        planner, key = _planner(name, factory, robot)
        if warmup and key not in _CACHE["warm"]:
            planner.plan(problem, world=world)  # untimed warm-up
            _CACHE["warm"].add(key)
        for k in range(int(repeat)):
            t0 = time.perf_counter()
            sol = planner.plan(problem, world=world)
            dt = time.perf_counter() - t0
            chk = independent_check(problem, world, robot, sol, verifier)
            ts = sol.timing_s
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
                "check_failures": list(chk.failures),
                "success": bool(sol.success and chk.ok),
                "warnings": list(sol.warnings),
                "plan_time_s": dt,
                "reported_total_s": float(ts.total or 0.0),
                "map_time_s": map_time,
                "stages": stages,
            }
            rec.update(chk.figures)
            out.append(rec)
            log.info("%s / %s: %s, check %s, %.3f s", problem.name, name, sol.status, chk.ok, dt)
    return out


def run_bench(
    paths,
    planners=("wbmp", "ompl", "sequential"),
    repeat: int = 1,
    workers: int = 1,
    progress: bool = True,
    warmup: bool = True,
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
        Processes (1: this process).
    progress : bool
        Rich progress bar on stderr.
    warmup : bool
        One untimed plan per planner and process before timing.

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

    with bar:
        task = bar.add_task("bench", total=len(files))
        if workers <= 1:
            for f in files:
                bar.update(task, description=f"{Path(f).stem}")
                recs = run_problem(f, specs, repeat, warmup)
                records += recs
                done(f, recs)
                bar.advance(task)
        else:
            ctx = mp.get_context("spawn")
            with cf.ProcessPoolExecutor(max_workers=int(workers), mp_context=ctx) as ex:
                futs = {ex.submit(run_problem, str(f), names, repeat, warmup): f for f in files}
                for fut in cf.as_completed(futs):
                    recs = fut.result()
                    records += recs
                    done(futs[fut], recs)
                    bar.advance(task)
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
        workers=int(workers),
    )


def _progress(enabled: bool):
    from rich.console import Console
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
