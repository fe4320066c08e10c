"""Families of generated problems on sensed or recorded worlds: Kinect rooms, real ROS maps.

See :mod:`wbmp.bench.families` for the family contract and the other families.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np

from wbmp.bench import generate as g
from wbmp.bench.families import (
    FAR_DEPTH,
    VIEW_CONE,
    blocked_mask,
    family_room,
    rename_problem,
    xy_footprint,
)
from wbmp.bench.generate_map import index_map, map_problem
from wbmp.paths import problems_dir
from wbmp.perception.costmap import BaseCostmap, footprint_clearance

_SITES: dict = {}


def far_side_line(gp):
    """(axis, sign, at): the line ``coord[axis] = at`` with the near side (start, corridor,
    approach, target) at ``sign * (coord - at) < 0`` and ``FAR_DEPTH`` m or more beyond
    it; the deepest such line, or None."""
    W, H = gp.info["room"]
    data = gp.data
    ras = g.Raster(W, H)
    near = ras.disc(data["start"]["base"][:2], g.START_RADIUS)
    pts = gp.info["corridor"]
    for a, b in zip(pts[:-1], pts[1:], strict=False):
        near |= ras.segment(a, b, g.CORRIDOR_WIDTH / 2)
    near |= ras.rect(*gp.approach)
    t0, t1 = gp.info["target_obstacles"]
    for ob in data["world"]["obstacles"][t0:t1]:
        near |= xy_footprint(ob, ras)
    best = None
    for axis, coords, length in ((0, ras.X, W), (1, ras.Y, H)):
        vals = coords[near]
        for sign in (1, -1):
            at = vals.max() + 0.3 if sign > 0 else vals.min() - 0.3
            depth = (length - g.WALL_T - at) if sign > 0 else (at - g.WALL_T)
            if depth >= FAR_DEPTH and (best is None or depth > best[3]):
                best = (axis, sign, float(at), float(depth))
    return None if best is None else best[:3]


def _views(gp, rng, line):
    """Kinect views on the near side facing away from ``line`` (yaw within VIEW_CONE)."""

    axis, sign, at = line
    away = math.atan2(0.0, -sign) if axis == 0 else math.atan2(-sign, 0.0)
    target = np.asarray(gp.data["goal"]["end_effector"]["position"][:2], float)

    def yaw_at(p):
        d = math.atan2(target[1] - p[1], target[0] - p[0])
        off = math.remainder(d - away, 2 * math.pi)
        return math.remainder(away + float(np.clip(off, -VIEW_CONE, VIEW_CONE)), 2 * math.pi)

    start = np.asarray(gp.data["start"]["base"][:2], float)
    views = [[g.rnd(start[0]), g.rnd(start[1]), g.rnd(yaw_at(start))]]
    W, H = gp.info["room"]
    _, blocked = blocked_mask(gp.data["world"]["obstacles"], W, H)
    cmap = BaseCostmap.from_blocked(blocked, (0.0, 0.0), g.RESOLUTION)
    pts = np.array(gp.info["corridor"], float)
    seg = np.linspace(0, 1, 40)
    legs = zip(pts[:-1], pts[1:], strict=False)
    line_pts = np.concatenate([a + (b - a) * seg[:, None] for a, b in legs])
    ok = [
        p
        for p in line_pts
        if 1.2 < np.linalg.norm(p - target) < 3.0 and sign * (p[axis] - at) < -0.8
    ]
    for p in ok[:: max(1, len(ok) // 2)][: int(rng.integers(1, 3))]:
        v = [g.rnd(p[0]), g.rnd(p[1]), g.rnd(yaw_at(p))]
        if min(math.dist(v[:2], w[:2]) for w in views) < 0.3:
            continue
        if footprint_clearance(cmap, g.FOOTPRINT, np.array([v]))[0] >= g.VIEW_CLEARANCE:
            views.append(v)
    return views


def _hidden_clutter(gp, rng, line):
    """1-3 boxes on the far side (truth the robot never sees)."""
    axis, sign, at = line
    W, H = gp.info["room"]
    ras, blocked = blocked_mask(gp.data["world"]["obstacles"], W, H)
    out = []
    for _ in range(int(rng.integers(1, 4))):
        sz = (rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.6), rng.uniform(0.5, 1.5))
        lim = (W, H)[axis] - g.WALL_T - 0.5
        u = rng.uniform(at + 0.5, lim) if sign > 0 else rng.uniform(g.WALL_T + 0.5, at - 0.5)
        v = rng.uniform(0.6, (H, W)[axis] - 0.6)
        xy = (u, v) if axis == 0 else (v, u)
        ob = g.box(sz, (xy[0], xy[1], sz[2] / 2), rng.uniform(0, math.pi))
        fp = xy_footprint(ob, ras)
        coords = (ras.X if axis == 0 else ras.Y)[fp]
        if len(coords) == 0 or (sign * (coords - at)).min() < 0.1 or (fp & blocked).any():
            continue
        blocked |= g.dilate(fp, 2)
        out.append(ob)
    return out


def kinect(seed, index, out_dir=None, unknown="free"):
    """A Kinect-sensed room whose far side was never seen (``world.unknown`` as given)."""
    family = f"kinect_{unknown}"
    rng = np.random.default_rng([int(seed), int(index), 104 if unknown == "free" else 105])
    for k in range(g.MAX_ATTEMPTS // 10):
        gp = family_room(family, seed, index, k, kinect=False)
        line = far_side_line(gp)
        if line is None:
            continue
        data = copy.deepcopy(gp.data)
        gp = g.GeneratedProblem(gp.name, data, gp.header, gp.approach, gp.kind, dict(gp.info))
        hidden = _hidden_clutter(gp, rng, line)
        data["world"]["obstacles"] += hidden
        gp.info["hidden"] = len(hidden)
        views = _views(gp, rng, line)
        # the robot starts at the first view, facing as it does there (its own volume is
        # cleared at a view: with unknown occupied, it is what makes the start free)
        data["start"]["base"][2] = views[0][2]
        data["world"]["sensing"] = {"mode": "kinect", "views": views}
        data["world"]["unknown"] = unknown
        axis, sign, at = line
        gp.info["far_side"] = {"axis": axis, "sign": sign, "at": round(at, 3)}
        rel = ">" if sign > 0 else "<"
        note = (
            f"Kinect views only where {'xy'[axis]} {'<' if sign > 0 else '>'} {at:.2f} m, "
            f"facing away; the far side ({'xy'[axis]} {rel} {at:.2f} m) never seen, "
            f"unknown {unknown}"
        )
        return rename_problem(gp, family, seed, index, note)
    return None


def kinect_free(seed, index, out_dir=None):
    """:func:`kinect` with ``world.unknown: free``."""
    return kinect(seed, index, out_dir, "free")


def kinect_occupied(seed, index, out_dir=None):
    """:func:`kinect` with ``world.unknown: occupied``."""
    return kinect(seed, index, out_dir, "occupied")


# --------------------------------------------------------------------------- real maps
def bundled_maps() -> list:
    """The ROS map YAMLs bundled in ``problems/maps`` (sorted)."""

    return sorted(Path(problems_dir(), "maps").glob("*/*.yaml"))


def real_map(seed, index, out_dir):
    """A reach on a bundled ROS map drawn for ``(seed, index)`` (or None)."""

    maps = bundled_maps()
    rng = np.random.default_rng([int(seed), int(index), 106])
    m = maps[int(rng.integers(len(maps)))]
    if str(m) not in _SITES:
        _SITES[str(m)] = index_map(m)
    name = f"real_map_s{seed}_{index:03d}"
    gp = map_problem(_SITES[str(m)], seed, 1_000_000 * 6 + index, out_dir or ".", name=name)
    if gp is None:
        return None
    gp.info["family"] = "real_map"
    gp.info["map"] = m.parent.name
    gp.header = f"# wbmp bench --fresh, family real_map (seed {seed}, index {index})\n" + gp.header
    return gp
