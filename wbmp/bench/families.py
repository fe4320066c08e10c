"""Named families of generated static problems (for test splits drawn at evaluation time).

Each family is a function ``(seed, index, out_dir) -> GeneratedProblem | None``
(None: no room of the family could be drawn from this ``(seed, index)``), and
deterministic for ``(seed, index)``. Their rooms start from the rooms of
:mod:`wbmp.bench.generate` (a reserved corridor from the start to a reserved
approach area in front of the target, clutter outside them) and add:

``rooms``
    the generator of ``problems/bench`` itself (mixed kinds and sensing);
``door``
    a wall across the room between the start and the target with a door
    ``DOOR_WIDTH`` (0.95-1.15 m) wide where the corridor crosses it; clutter near
    the wall is taken out; the base's costmap must still join start and approach;
``shelf``
    the target in a shelf compartment, always with a tool orientation;
``clutter``
    a table target with 2-4 objects on the table top round the target and 1-2 on
    the floor beside the approach area;
``kinect_free`` / ``kinect_occupied``
    simulated Kinect sensing with views only on the *near side* of a line across
    the room (start, corridor, approach and target are on it), each view facing
    away from the line (yaw within ``VIEW_CONE`` of the away direction, so with the
    Kinect's 31.4 deg half field of view no ray reaches the line); the far side,
    which holds hidden clutter, is never seen; ``world.unknown`` ``free`` or
    ``occupied``;
``real_map``
    a reach on one of the bundled ROS maps (:mod:`wbmp.bench.generate_map`).

Feasibility is not claimed by construction: a problem of a family is kept for a
test split only when a planner of the bench witnesses it (:mod:`wbmp.bench.witness`).
"""

from __future__ import annotations

import copy
import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from wbmp.bench import generate as g
from wbmp.perception.costmap import BaseCostmap, footprint_clearance, free_components

#: door width range, m
DOOR_WIDTH = (0.95, 1.15)
#: largest angle (rad) between a Kinect view of the kinect families and the away direction
VIEW_CONE = math.radians(40.0)
#: smallest depth of the unseen far side, m
FAR_DEPTH = 1.2
#: room draws per (seed, index) before a family gives up
TRIES = 12
#: family name -> number mixed into its room indices (families do not share rooms)
_OFFSET = {
    "door": 1,
    "shelf": 2,
    "clutter": 3,
    "kinect_free": 4,
    "kinect_occupied": 5,
    "real_map": 6,
    "approach_box": 7,
    "two_boxes": 8,
    "moved_obstacle": 9,
    "obstacle_removed": 10,
    "box_past_door": 11,
    "door_closes": 12,
}


def family_room(family, seed, index, k, **forced):
    """Base room number ``k`` of ``(seed, index)`` for ``family`` (:func:`generate_room`)."""
    return g.generate_room(seed, 1_000_000 * _OFFSET[family] + 100 * index + k, **forced)


def xy_footprint(ob, ras):
    """Floor cells under a primitive dict, whatever its height."""
    p = ob["pose"]
    if ob["type"] != "box":
        return ras.disc(p[:2], ob["radius"])
    return ras.rect(p[:2], ob["size"][:2], 2 * math.atan2(p[6], p[3]))


def blocked_mask(obstacles, W, H):
    """(raster, floor cells the base cannot enter: outside the room or under an obstacle)."""
    ras = g.Raster(W, H)
    blocked = ~ras.rect((W / 2, H / 2), (W - 2 * g.WALL_T, H - 2 * g.WALL_T), 0.0)
    for ob in obstacles:
        blocked |= g.footprint_of(ob, ras)
    return ras, blocked


def connected(obstacles, W, H, start, goal_xy) -> bool:
    """The start footprint is clear and start and ``goal_xy`` share a free component."""

    _, blocked = blocked_mask(obstacles, W, H)
    cmap = BaseCostmap.from_blocked(blocked, (0.0, 0.0), g.RESOLUTION)
    start = np.asarray(start, float)
    if footprint_clearance(cmap, g.FOOTPRINT, start[None])[0] < 0.15:
        return False
    labels = free_components(cmap, g.INSCRIBED)
    fc = start[:2] + g.FOOTPRINT_CENTRE_X * np.array([math.cos(start[2]), math.sin(start[2])])
    ls = labels[tuple(cmap.cell_of(fc[None])[0])]
    return bool(ls != 0 and ls == labels[tuple(cmap.cell_of(np.asarray(goal_xy)[None])[0])])


def shortest_route(obstacles, W, H, start, goal_xy, step: int = 4):
    """The shortest path (K, 2) of the base's footprint centre from ``start`` (x, y, theta)
    to ``goal_xy``, m, through the cells where the base's inscribed circle fits (8-connected,
    steps near obstacles cost up to 3 x), every ``step``-th cell; None when there is none."""

    _, blocked = blocked_mask(obstacles, W, H)
    cmap = BaseCostmap.from_blocked(blocked, (0.0, 0.0), g.RESOLUTION)
    free = cmap.dist >= g.INSCRIBED
    nx, ny = free.shape
    ids = np.arange(nx * ny).reshape(nx, ny)
    weight = 1.0 + 2.0 * np.clip(0.6 - cmap.dist, 0.0, None) / 0.6
    rows, cols, vals = [], [], []
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
        a = free[max(0, -di) : nx - max(0, di), max(0, -dj) : ny - max(0, dj)]
        b = free[max(0, di) :, max(0, dj) : ny + min(0, dj) or None][: a.shape[0], : a.shape[1]]
        ia = ids[max(0, -di) : nx - max(0, di), max(0, -dj) : ny - max(0, dj)]
        ib = ia + di * ny + dj
        ok = a & b
        wa = weight.ravel()[ia[ok]] + weight.ravel()[ib[ok]]
        rows += [ia[ok]]
        cols += [ib[ok]]
        vals += [0.5 * wa * math.hypot(di, dj) * g.RESOLUTION]
    r, c, v = (np.concatenate(x) for x in (rows, cols, vals))
    graph = coo_matrix((np.r_[v, v], (np.r_[r, c], np.r_[c, r])), shape=(nx * ny,) * 2).tocsr()
    th = float(start[2])
    fc = np.asarray(start[:2], float) + g.FOOTPRINT_CENTRE_X * np.array(
        [math.cos(th), math.sin(th)]
    )
    i0 = int(ids[tuple(cmap.cell_of(fc[None])[0])])
    i1 = int(ids[tuple(cmap.cell_of(np.asarray(goal_xy, float)[None])[0])])
    if not (free.ravel()[i0] and free.ravel()[i1]):
        return None
    dist, pred = dijkstra(graph, indices=i0, return_predecessors=True)
    if not np.isfinite(dist[i1]):
        return None
    path = [i1]
    while path[-1] != i0:
        path.append(int(pred[path[-1]]))
    path = path[::-1]
    xs, ys = cmap.cell_centres()
    pts = np.array([(xs[k // ny], ys[k % ny]) for k in path[::step] + [path[-1]]])
    return np.vstack([fc, pts])


def rename_problem(gp, family, seed, index, note):
    """Name ``gp`` after its family, seed and index; a header line with ``note``."""
    gp.name = f"{family}_s{seed}_{index:03d}"
    gp.data["name"] = gp.name
    gp.header = f"# wbmp bench --fresh, family {family} (seed {seed}, index {index}): {note}\n" + (
        gp.header.replace("# wbmp bench generate", "# base room: wbmp bench generate")
    )
    gp.info["family"] = family
    return gp


# --------------------------------------------------------------------------- door
def add_door(gp, rng):
    """``gp`` with a wall and door across its corridor (a new object), or None."""
    W, H = gp.info["room"]
    pts = np.array(gp.info["corridor"], float)
    s0 = 0.0
    total = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())
    for a, b in zip(pts[:-1], pts[1:], strict=False):
        d = b - a
        L = float(np.linalg.norm(d))
        axis = 0 if abs(d[0]) >= abs(d[1]) else 1
        lo, hi = max(1.6 - s0, 0.0) / L, (L - max(1.3 - (total - s0 - L), 0.0)) / L
        if L < 1e-6 or hi <= lo or abs(d[axis]) < 2.0:
            s0 += L
            continue
        p = a + rng.uniform(lo, hi) * d
        door = _door_at(gp, p, axis, float(rng.uniform(*DOOR_WIDTH)))
        if door is not None:
            return door
        s0 += L
    return None


def _door_at(gp, p, axis, width):
    W, H = gp.info["room"]
    span = (H, W)[axis]  # length of the wall (along the other axis)
    other = 1 - axis
    c = float(p[axis])
    lo_ok, hi_ok = g.WALL_T + width / 2 + 0.1, span - g.WALL_T - width / 2 - 0.1
    centre = float(np.clip(p[other], lo_ok, hi_ok))
    if abs(centre - p[other]) > 0.1:
        return None
    data = copy.deepcopy(gp.data)
    obs = data["world"]["obstacles"]
    t0, t1 = gp.info["target_obstacles"]
    start = np.array(data["start"]["base"], float)
    a_c, a_size, a_yaw = gp.approach
    ras = g.Raster(W, H)
    pieces = []
    for y0, y1, nm in (
        (0.0, centre - width / 2, "divider_a"),
        (centre + width / 2, span, "divider_b"),
    ):
        mid, ln = (y0 + y1) / 2, y1 - y0
        xyz = (c, mid, g.WALL_H / 2) if axis == 0 else (mid, c, g.WALL_H / 2)
        size = (g.WALL_T, ln, g.WALL_H) if axis == 0 else (ln, g.WALL_T, g.WALL_H)
        pieces.append({"name": nm, **g.box(size, xyz)})
    band = np.zeros_like(ras.X, bool)
    for ob in pieces:
        grown = dict(ob, size=[ob["size"][0] + 0.1, ob["size"][1] + 0.1, ob["size"][2]])
        band |= xy_footprint(grown, ras)
    near_door = ras.disc((c, centre) if axis == 0 else (centre, c), 1.0)
    if (band & ras.rect(a_c, a_size, a_yaw)).any() or (
        band & ras.disc(start, g.START_RADIUS)
    ).any():
        return None
    if any((band & xy_footprint(ob, ras)).any() for ob in obs[t0:t1]):
        return None
    target = np.asarray(data["goal"]["end_effector"]["position"], float)
    if np.sign(start[axis] - c) == np.sign(a_c[axis] - c) or np.sign(target[axis] - c) != np.sign(
        a_c[axis] - c
    ):
        return None
    keep = obs[:t1] + [
        ob for ob in obs[t1:] if not (xy_footprint(ob, ras) & (band | near_door)).any()
    ]
    data["world"]["obstacles"] = keep + pieces
    if not connected(data["world"]["obstacles"], W, H, start, a_c):
        return None
    info = dict(gp.info)
    info["door"] = {
        "axis": axis,
        "at": round(c, 3),
        "centre": round(centre, 3),
        "width": round(width, 3),
        "point": [round(float(v), 3) for v in ((c, centre) if axis == 0 else (centre, c))],
    }
    return g.GeneratedProblem(gp.name, data, gp.header, gp.approach, gp.kind, info)


def door(seed, index, out_dir=None, kinect=False):
    """A room split by a wall with a door on the way to the target (or None)."""
    rng = np.random.default_rng([int(seed), int(index), 101])
    for k in range(TRIES):
        gp = add_door(family_room("door", seed, index, k, kinect=kinect), rng)
        if gp is not None:
            d = gp.info["door"]
            note = f"wall at {'xy'[d['axis']]} = {d['at']:.2f} m, door {d['width']:.2f} m wide"
            gp.data["world"]["sensing"] = {"mode": "exact"}
            return rename_problem(gp, "door", seed, index, note)
    return None


def shelf(seed, index, out_dir=None):
    """A target in a shelf compartment with a tool orientation."""
    gp = family_room("shelf", seed, index, 0, kind="shelf", oriented=True, kinect=False)
    return rename_problem(gp, "shelf", seed, index, "shelf compartment, tool orientation given")


# --------------------------------------------------------------------------- clutter
def clutter(seed, index, out_dir=None):
    """A table target with objects on the table round it and beside the approach."""
    rng = np.random.default_rng([int(seed), int(index), 103])
    for k in range(TRIES):
        gp = family_room("clutter", seed, index, k, kind="table", kinect=False)
        out = _add_clutter(gp, rng)
        if out is not None:
            return rename_problem(
                out, "clutter", seed, index, f"{out.info['clutter']} objects round"
            )
    return None


def _add_clutter(gp, rng):
    W, H = gp.info["room"]
    c, size, yaw = gp.info["table"]
    data = copy.deepcopy(gp.data)
    target = np.asarray(data["goal"]["end_effector"]["position"], float)
    n_edge = np.asarray(gp.info["edge_normal"], float)
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    added = []
    for _ in range(int(rng.integers(2, 5))):
        for _try in range(30):
            ang, r = rng.uniform(-math.pi, math.pi), rng.uniform(0.2, 0.45)
            p = target[:2] + r * np.array([math.cos(ang), math.sin(ang)])
            if (p - target[:2]) @ n_edge > 0.05:  # not between the target and the robot
                continue
            local = R.T @ (p - np.asarray(c))
            sz = (rng.uniform(0.06, 0.18), rng.uniform(0.06, 0.18), rng.uniform(0.08, 0.3))
            if np.any(np.abs(local) + max(sz[:2]) > np.asarray(size[:2]) / 2 - 0.03):
                continue
            if any(np.linalg.norm(p - q) < 0.2 for q in added):
                continue
            z = size[2] + sz[2] / 2
            data["world"]["obstacles"].append(g.box(sz, (p[0], p[1], z), rng.uniform(0, math.pi)))
            added.append(p)
            break
    a_c, a_size, a_yaw = gp.approach
    t_dir = np.array([math.cos(a_yaw), math.sin(a_yaw)])
    ras, blocked = blocked_mask(data["world"]["obstacles"], W, H)
    reserved = ras.rect(a_c, a_size, a_yaw)
    for ptt in gp.info["corridor"][:-1]:
        reserved |= ras.disc(ptt, g.START_RADIUS)
    pts = gp.info["corridor"]
    for a, b in zip(pts[:-1], pts[1:], strict=False):
        reserved |= ras.segment(a, b, g.CORRIDOR_WIDTH / 2)
    floor = 0
    for side in rng.permutation([-1, 1])[: int(rng.integers(1, 3))]:
        sz = (rng.uniform(0.3, 0.5), rng.uniform(0.3, 0.5), rng.uniform(0.5, 1.0))
        p = a_c + side * t_dir * (a_size[0] / 2 + rng.uniform(0.3, 0.6))
        ob = g.box(sz, (p[0], p[1], sz[2] / 2), rng.uniform(0, math.pi))
        fp = g.dilate(xy_footprint(ob, ras), 2)
        if (fp & (reserved | blocked)).any():
            continue
        data["world"]["obstacles"].append(ob)
        blocked |= fp
        floor += 1
    if len(added) + floor < 3:
        return None
    if not connected(data["world"]["obstacles"], W, H, data["start"]["base"], a_c):
        return None
    info = dict(gp.info, clutter=len(added) + floor)
    return g.GeneratedProblem(gp.name, data, gp.header, gp.approach, gp.kind, info)
