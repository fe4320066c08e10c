"""Reaching problems on a real ROS map, feasible by construction (``wbmp bench generate --map``).

The map is extruded to ``wall_height`` over its whole extent (unknown cells count
as occupied: they are walls or unexplored space) and indexed exactly as the
planner does (:class:`wbmp.planning.index.WorldIndex`: base costmap, the
components where the base's inscribed circle fits, obstacle-aware distances).
Each problem is drawn from ``numpy.random.default_rng([seed, index])``:

* the **target** lies ``offset`` ∈ [0.10, 0.20] m off an obstacle face (a free
  cell whose 2-D distance to the map equals the offset, on a flat stretch of face:
  distance gradient ≈ 1 and the same offset ±0.3 m along the face), at a height
  in [0.75, 1.2] m, with the 3-D SDF there at least ``offset`` − half a voxel;
* a **roomy approach**: the point 0.8–1.0 m out along the face normal is at least
  0.6 m from every obstacle (room to turn in place), lies in the main free
  component, and the base placed there facing the face clears the map by 0.1 m;
* the **start** is a pose in the same component whose footprint clears the map by
  0.15 m, whose obstacle-aware distance to the approach point is at least
  ``min_route`` (5 m by default), heading drawn at random, and from which the base
  drives to the approach pose along the 2-D route (turning in place and driving
  straight, every pose clear of the map by 5 cm).

All problems of one map share its bounds and resolution, so one process builds the
world once for all of them (:class:`wbmp.planning.index.IndexedWorlds`).
"""

from __future__ import annotations

import os
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wbmp.bench.generate import GeneratedProblem
from wbmp.perception import build_world
from wbmp.perception.costmap import footprint_clearance
from wbmp.perception.rosmap import read_map
from wbmp.planning.index import WorldIndex
from wbmp.planning.seed.base_route import route_poses
from wbmp.problem import Problem
from wbmp.robot import load_robot

WALL_HEIGHT = 2.0
OFFSET = (0.10, 0.20)
HEIGHT = (0.75, 1.20)
APPROACH = (0.8, 1.0)
ROOMY = 0.6
APPROACH_CLEARANCE = 0.10
START_CLEARANCE = 0.15
MIN_ROUTE = 5.0
ATTEMPTS = 400


@dataclass
class MapSite:
    """The indexed map: the world spec used for every problem and the planner's context."""

    map_yaml: Path
    world: dict
    ctx: object
    sdf: object
    main: int


def map_world(map_yaml, bounds=None, unknown="occupied") -> dict:
    """The ``world:`` mapping of problems on ``map_yaml`` (whole map extent by default)."""

    rmap = read_map(map_yaml)
    if bounds is None:
        lo = rmap.origin[:2]
        hi = lo + np.array(rmap.data.shape) * rmap.resolution
        bounds = [[*map(float, lo), 0.0], [*map(float, hi), WALL_HEIGHT]]
    return {
        "bounds": [[round(float(v), 3) for v in b] for b in bounds],
        "resolution": float(rmap.resolution),
        "occupancy_map": str(Path(map_yaml).resolve()),
        "wall_height": WALL_HEIGHT,
        "sensing": {"mode": "exact"},
        "unknown": unknown,
    }


def index_map(map_yaml, bounds=None, unknown="occupied", robot=None) -> MapSite:
    """Build and index the world of ``map_yaml`` once (see the module docstring)."""

    robot = robot or load_robot("robuter_ulm")
    world = map_world(map_yaml, bounds, unknown)
    lo, hi = np.array(world["bounds"][0]), np.array(world["bounds"][1])
    mid = [float(v) for v in (lo + hi)[:2] / 2]
    problem = Problem.from_dict(
        {"start": {"base": [*mid, 0.0]}, "goal": {"base": [*mid, 0.0]}, "world": world}
    )
    w = build_world(problem, robot)
    ctx, _ = WorldIndex(w).context(robot, 0.05)
    counts = np.bincount(ctx.labels.ravel())
    counts[0] = 0
    return MapSite(Path(map_yaml), world, ctx, w.sdf, int(np.argmax(counts)))


def _flat_face_targets(site, offset):
    """Cells (K, 2) at ``offset`` m from the map on flat faces, and their normals (K, 2)."""
    cm = site.ctx.costmap
    d = cm.dist
    gx, gy = np.gradient(d, cm.resolution)
    mag = np.hypot(gx, gy)
    ok = (np.abs(d - offset) <= 0.5 * cm.resolution) & (mag > 0.9) & (mag < 1.1)
    ij = np.argwhere(ok)
    n = np.stack([gx[ok], gy[ok]], axis=1) / mag[ok][:, None]
    return ij, n


def _site_ok(site, xy, normal, offset, rng):
    """(approach pose (3,), approach centre (2,)) when the face at ``xy`` is roomy, else None."""

    ctx, cm = site.ctx, site.ctx.costmap
    tangent = np.array([-normal[1], normal[0]])
    along = cm.query(np.array([xy + 0.3 * tangent, xy - 0.3 * tangent]))
    if np.any(np.abs(along - offset) > 0.05):
        return None
    centre = xy + normal * rng.uniform(*APPROACH)
    i, j = cm.cell_of(centre[None])[0]
    if site.ctx.labels[i, j] != site.main or cm.query(centre[None])[0] < ROOMY:
        return None
    th = float(np.arctan2(-normal[1], -normal[0]))
    base = np.r_[centre - 0.0725 * np.array([np.cos(th), np.sin(th)]), th]
    clr = footprint_clearance(cm, ctx.robot.footprint_circles, base[None])[0]
    return (base, centre) if clr >= APPROACH_CLEARANCE else None


def start_on_route(site, approach, rng, route=(MIN_ROUTE, np.inf)):
    """A start pose (3,) ``route`` m (obstacle-aware) from the approach pose, or None.

    The base must be able to drive from it to the approach pose along the 2-D route
    (turn in place and drive straight, every pose clear of the map by the default
    clearance: :func:`wbmp.planning.seed.base_route.route_poses`).
    """

    ctx, cm = site.ctx, site.ctx.costmap
    approach_centre = ctx.footprint_centre(approach)
    geo = ctx.geodesic_from(approach_centre)
    ok = (ctx.labels == site.main) & (geo >= route[0]) & (geo <= route[1]) & (cm.dist > 0.45)
    ij = np.argwhere(ok)
    if len(ij) == 0:
        return None, None
    xs, ys = cm.cell_centres()
    for k in rng.permutation(len(ij))[:20]:
        th = float(rng.uniform(-np.pi, np.pi))
        c = np.array([xs[ij[k, 0]], ys[ij[k, 1]]])
        base = np.r_[c - 0.0725 * np.array([np.cos(th), np.sin(th)]), th]
        if footprint_clearance(cm, ctx.robot.footprint_circles, base[None])[0] < START_CLEARANCE:
            continue
        poses, _, failed = route_poses(ctx, base, approach, ctx.clearance)
        if poses is not None and failed is None:
            return base, float(geo[ij[k, 0], ij[k, 1]])
    return None, None


def map_problem(site, seed: int, index: int, out_dir, route=(MIN_ROUTE, np.inf), name=None):
    """One problem on ``site`` (a :class:`GeneratedProblem`) or None after ``ATTEMPTS`` draws."""
    rng = np.random.default_rng([int(seed), int(index)])
    cm = site.ctx.costmap
    xs, ys = cm.cell_centres()
    for _ in range(ATTEMPTS):
        offset = float(rng.uniform(*OFFSET))
        ij, normals = _flat_face_targets(site, offset)
        if len(ij) == 0:
            continue
        k = int(rng.integers(len(ij)))
        xy = np.array([xs[ij[k, 0]], ys[ij[k, 1]]])
        ok = _site_ok(site, xy, normals[k], offset, rng)
        if ok is None:
            continue
        z = float(rng.uniform(*HEIGHT))
        target = np.r_[xy, z]
        if site.sdf.query(target[None])[0] < offset - 0.5 * cm.resolution:
            continue
        start, length = start_on_route(site, ok[0], rng, route)
        if start is None:
            continue
        return _problem(site, seed, index, out_dir, target, offset, start, length, ok[0], name)
    return None


def _problem(site, seed, index, out_dir, target, offset, start, length, approach, name):
    stem = site.map_yaml.parent.name or site.map_yaml.stem
    name = name or f"{stem}_{index:03d}"
    world = dict(site.world)
    world["occupancy_map"] = os.path.relpath(site.map_yaml.resolve(), Path(out_dir).resolve())
    data = {
        "name": name,
        "robot": "robuter_ulm",
        "start": {"base": [round(float(v), 3) for v in start], "arm": "home"},
        "goal": {"end_effector": {"position": [round(float(v), 3) for v in target]}},
        "world": world,
        "options": {"seed": int(seed)},
    }
    header = (
        f"Generated by `wbmp bench generate --map` (seed {seed}, index {index}) on "
        f"{site.map_yaml.parent.name}/{site.map_yaml.name}: target {offset:.2f} m off an "
        f"obstacle face at {target[2]:.2f} m; roomy approach at "
        f"({approach[0]:.2f}, {approach[1]:.2f}); start {length:.1f} m away by the "
        f"obstacle-aware route. Unknown cells count as occupied."
    )
    header = "".join(f"# {line}\n" for line in textwrap.wrap(header, 98))
    yaw = float(approach[2])
    return GeneratedProblem(
        name, data, header, (approach[:2], (0.0, 0.0), yaw), "face", {"route_m": length}
    )


def generate_map_problems(map_yaml, n: int, seed: int, out_dir, site=None) -> list:
    """``n`` problems on one map (fewer when the map has no room for more)."""
    site = site or index_map(map_yaml)
    out = []
    for index in range(int(n)):
        gp = map_problem(site, seed, index, out_dir)
        if gp is not None:
            out.append(gp)
    return out
