"""Scaling runs (``wbmp bench --scaling``): wbmp time and memory against room size and clutter.

Rooms are generated in code with a fixed seed: 0.1 m walls 2 m high, random
1.2 × 0.8 × 0.75 m tables (about one per 15 m²) kept away from the start and
the target, the target table near the far wall with the tool target 0.15 m
inside its near edge at 0.9 m. Two series:

* size: 8 × 6, 12 × 10, 18 × 14 and 25 × 25 m rooms;
* clutter: a 12 × 10 m room with 0, 10, 20 and 40 extra random boxes;
* route: reaches in the real AWS small house (25 × 25 m ROS map, ``wbmp bench
  generate --map``) with routes of about 3, 5, 10 and 15 m, same map;
* area: the 5 m reach of the route series in square windows of 10, 15, 20 and
  25 m of the same map (route fixed, map area growing).

Per case: world build time, wbmp planning time per stage (after one untimed
warm-up plan in the process; ``other`` is the planning time outside the named
stages: context, costmap and verifier set-up), status, and memory: the peak of traced Python /
NumPy allocations (``tracemalloc``) while building the world and, in a second
untimed plan, while planning, plus the process's peak RSS so far
(``resource.getrusage``).
"""

from __future__ import annotations

import copy
import logging
import resource
import time
import tracemalloc

import numpy as np

from wbmp.bench.generate_map import index_map, map_problem, start_on_route
from wbmp.bench.report import STAGES
from wbmp.bench.runner import EVALUATIONS
from wbmp.paths import problems_dir
from wbmp.perception import build_world
from wbmp.planning import Planner
from wbmp.planning.index import WorldIndex
from wbmp.problem import Problem
from wbmp.robot import load_robot

log = logging.getLogger("wbmp")

SIZES = ((8.0, 6.0), (12.0, 10.0), (18.0, 14.0), (25.0, 25.0))
#: the real house map of the route and area series, and their route-length ranges (m) and
#: square window sides (m)
HOUSE_MAP = problems_dir() / "maps/aws_small_house/map.yaml"
ROUTES = ((2.5, 3.5), (4.5, 5.5), (9.0, 11.0), (14.0, 16.0))
AREAS = (10.0, 15.0, 20.0, 25.0)
CLUTTER = (0, 10, 20, 40)
START = (1.0, 1.0, 0.0)


def _box(size, x, y, yaw=0.0):
    c, s = np.cos(yaw / 2), np.sin(yaw / 2)
    return {
        "type": "box",
        "size": list(map(float, size)),
        "pose": [float(x), float(y), float(size[2]) / 2, float(c), 0.0, 0.0, float(s)],
    }


def room_problem(width, height, n_boxes=0, seed=0, name=None) -> dict:
    """Problem dict (docs/design.md §3) of a generated room with one reach; exact sensing."""
    rng = np.random.default_rng(seed)
    W, H = float(width), float(height)
    obs = [
        _box((W, 0.1, 2.0), W / 2, 0.05),
        _box((W, 0.1, 2.0), W / 2, H - 0.05),
        _box((0.1, H, 2.0), 0.05, H / 2),
        _box((0.1, H, 2.0), W - 0.05, H / 2),
    ]
    tx, ty = W - 1.6, H / 2  # target table centre
    obs.append(_box((1.2, 0.8, 0.75), tx, ty))
    target = [tx - 0.6 + 0.15, ty, 0.9]
    keep = [(START[0], START[1], 1.8), (tx - 1.2, ty, 2.0), (tx, ty, 1.0)]

    def place(size, passage, tries=200):
        for _ in range(tries):
            x, y = rng.uniform(0.6, W - 0.6), rng.uniform(0.6, H - 0.6)
            r = 0.5 * np.hypot(size[0], size[1])
            if all(np.hypot(x - kx, y - ky) > kr + r for kx, ky, kr in keep):
                keep.append((x, y, r + passage))  # leave a passage between obstacles
                return _box(size, x, y, rng.uniform(0, np.pi))
        return None

    for _ in range(int(W * H / 15)):
        b = place((1.2, 0.8, 0.75), 0.9)
        if b:
            obs.append(b)
    for _ in range(int(n_boxes)):
        b = place(tuple(rng.uniform([0.3, 0.3, 0.4], [0.6, 0.6, 1.2])), 0.45)
        if b:
            obs.append(b)
    return {
        "name": name or f"room_{W:g}x{H:g}_{n_boxes}",
        "robot": "robuter_ulm",
        "start": {"base": list(START), "arm": "home"},
        "goal": {"end_effector": {"position": target}},
        "world": {
            "bounds": [[0, 0, 0], [W, H, 2.0]],
            "resolution": 0.05,
            "obstacles": obs,
            "sensing": {"mode": "exact"},
            "unknown": "free",
        },
        "options": {"seed": int(seed)},
    }


def house_cases() -> list:
    """[(series, label, problem dict)] of the two real-map series (see the module docstring).

    Route series: one target (with its roomy approach) and starts drawn at each route
    length, so only the drive grows. Area series: the ~5 m case in growing windows.
    """

    site = index_map(HOUSE_MAP)
    far = map_problem(site, 3, 0, HOUSE_MAP.parent, route=ROUTES[-1])
    if far is None:
        return []
    approach = np.r_[far.approach[0], far.approach[2]]
    out, five = [], None
    for k, (lo, hi) in enumerate(ROUTES):
        d = copy.deepcopy(far.data)
        d["world"]["occupancy_map"] = str(HOUSE_MAP.resolve())
        start, route = start_on_route(site, approach, np.random.default_rng([3, k]), (lo, hi))
        if start is None:
            continue
        d["start"]["base"] = [round(float(v), 3) for v in start]
        d["name"] = f"house_route_{route:.0f}m"
        out.append(("route", f"house, {route:.1f} m route", d))
        if five is None and lo >= 4.0:
            five = d
    ext = np.asarray(site.world["bounds"], float)
    for side in AREAS:
        if five is None:
            break
        d = copy.deepcopy(five)
        s0 = np.asarray(d["start"]["base"][:2], float)
        t0 = np.asarray(d["goal"]["end_effector"]["position"][:2], float)
        c = np.clip((s0 + t0) / 2, ext[0, :2] + side / 2, ext[1, :2] - side / 2)
        lo = np.maximum(c - side / 2, ext[0, :2])
        hi = np.minimum(c + side / 2, ext[1, :2])
        d["world"]["bounds"] = [[*map(float, lo), 0.0], [*map(float, hi), ext[1, 2]]]
        area = float(np.prod(hi - lo))
        d["name"] = f"house_area_{area:.0f}"
        out.append(("area", f"house, {area:.0f} m², same route", d))
    return out


def scaling_cases() -> list:
    """[(series, label, problem dict)] of every series."""
    out = [("size", f"{w:g} x {h:g} m", room_problem(w, h)) for w, h in SIZES]
    out += [("clutter", f"12 x 10 m, {n} boxes", room_problem(12, 10, n)) for n in CLUTTER]
    return out + house_cases()


def run_case(problem_dict, planner) -> dict:
    """Time and memory figures of one generated problem (see the module docstring)."""

    problem = Problem.from_dict(problem_dict)
    robot = load_robot(problem.robot_path)
    tracemalloc.start()
    t0 = time.perf_counter()
    world = build_world(problem, robot)
    index = WorldIndex(world)
    index.context(robot, problem.options.clearance)  # the per-world index, built once
    map_s = time.perf_counter() - t0
    map_peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    planner.prepare(problem)  # untimed: the NLP of each knot count, once per process
    t0 = time.perf_counter()
    sol = planner.plan(problem, world=world, index=index)
    # as the bench: the post-planning evaluations (truth report, execution check) left out
    evaluations = sum(float((sol.timing_s.extra or {}).get(k, 0.0)) for k in EVALUATIONS)
    plan_s = time.perf_counter() - t0 - evaluations
    tracemalloc.start()
    planner.plan(problem, world=world, index=index)
    plan_peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    ts = sol.timing_s
    stages = {s: float(getattr(ts, s, 0.0) or 0.0) for s in STAGES if s != "goal"}
    stages["goal"] = float((ts.extra or {}).get("goal", 0.0))
    return {
        "problem": problem.name,
        "voxels": int(np.prod(world.grid.shape)),
        "obstacles": len(problem_dict["world"].get("obstacles", ())),
        "status": sol.status,
        "map_s": map_s,
        "plan_s": plan_s,
        "stages": stages,
        "setup_s": plan_s - sum(stages.values()),
        "motion_s": sol.metrics.motion_time_s if sol.success else None,
        "map_peak_mb": map_peak / 2**20,
        "plan_peak_mb": plan_peak / 2**20,
        "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def run_scaling(progress: bool = True) -> list:
    """Run both series with one wbmp planner (warmed up on the first case); list of rows."""
    # lazy: rich loads only for terminal output
    from rich.console import Console

    # lazy: rich loads only for terminal output
    from rich.progress import Progress

    cases = scaling_cases()
    planner = Planner()
    first = Problem.from_dict(cases[0][2])
    planner.plan(first)  # warm-up, untimed
    rows = []
    with Progress(console=Console(stderr=True), disable=not progress) as bar:
        task = bar.add_task("scaling", total=len(cases))
        for series, label, d in cases:
            bar.update(task, description=label)
            row = run_case(d, planner)
            row.update(series=series, label=label)
            rows.append(row)
            bar.advance(task)
    return rows


def render_scaling(rows, console=None) -> None:
    """Print the scaling rows as a rich table."""
    # lazy: rich loads only for terminal output
    from rich.console import Console

    # lazy: rich loads only for terminal output
    from rich.table import Table

    console = console or Console()
    t = Table(title="wbmp scaling (time in s, memory in MB)")
    cols = [
        "series",
        "case",
        "voxels",
        "obst.",
        "status",
        "map",
        "plan",
        *STAGES,
        "other",
        "map peak",
        "plan peak",
        "max RSS",
    ]
    for c in cols:
        t.add_column(c, justify="left" if c in ("series", "case", "status") else "right")
    for r in rows:
        t.add_row(
            r["series"],
            r["label"],
            f"{r['voxels'] / 1e6:.1f} M",
            str(r["obstacles"]),
            r["status"],
            f"{r['map_s']:.2f}",
            f"{r['plan_s']:.2f}",
            *[f"{r['stages'][s]:.2f}" for s in STAGES],
            f"{r['setup_s']:.2f}",
            f"{r['map_peak_mb']:.0f}",
            f"{r['plan_peak_mb']:.0f}",
            f"{r['max_rss_mb']:.0f}",
        )
    console.print(t)
