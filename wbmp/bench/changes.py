"""Named families of generated *changing* problems (``world.events``, docs/design.md §3.2).

Each family is a function ``(seed, index, out_dir) -> GeneratedProblem | None``,
deterministic for ``(seed, index)``, built on the rooms of
:mod:`wbmp.bench.generate` (and the door rooms of :mod:`wbmp.bench.families`);
the changes are placed on the room's *construction route* (its reserved corridor
from the start to the approach area, through the door in door rooms):

``approach_box``
    a box put down on the final approach, where the reserved base pose was: the
    robot needs a new goal pose;
``two_boxes``
    two boxes on the route, put down at different times (the first from t = 0.3 s, the
    second at least 0.3 s later);
``moved_obstacle``
    an obstacle of the room's clutter moved onto the route;
``box_past_door``
    a box put down 1.0-1.4 m of route past the door of a door room, 0.25-0.45 m to one side;
``door_closes``
    the door of a door room closes (a leaf fills it): the goal side is sealed, so
    the expected outcome is that the robot stops safely with ``unreachable_goal``
    (``expect: unreachable_goal`` in the problem);
``obstacle_removed``
    a box standing on the route is taken away.

**When.** A change at point ``p`` (nearest extent ``r`` from its centre) happens
at ``t <= (|p - start| - r - FRONT - AHEAD) / v_max``: the robot, which drives at
most ``v_max`` (the model's base speed limit) and whose front is ``FRONT`` m ahead
of its base origin, is then still at least ``AHEAD`` = 1.5 m of route away from it
along *any* route (a route is never shorter than the straight line).

**Witness.** The *static twin* is the problem with every obstacle in every state it
takes, present from the start (added boxes present, a moved obstacle at both
poses, a removed one present): a motion that avoids the twin's obstacles is free at
every time of the run. The problem is kept when some planner solves the twin (judged
by :mod:`wbmp.bench.witness`). For ``door_closes`` the twin is sealed by
construction (checked on the base costmap) and the witness is the problem at t = 0.
"""

from __future__ import annotations

import copy
import functools
import math

import numpy as np

from wbmp.bench import generate as g
from wbmp.bench.families import add_door, connected, family_room, shortest_route
from wbmp.robot import load_robot

#: route (m) the robot is at least away from a change when it happens
AHEAD = 1.5
#: base origin to the front of the base, m
FRONT = 0.585
#: room draws per (seed, index) before a family gives up
TRIES = 12
#: earliest event time, s (the robot is under way)
EARLIEST = 0.8


@functools.lru_cache(maxsize=1)
def v_max() -> float:
    """The model's base speed limit, m/s (the bound of the event times)."""

    return float(load_robot("robuter_ulm").limits.base_speed)


def latest_time(start_xy, point, radius) -> float:
    """The latest event time (s) of a change at ``point`` (see the module docstring)."""
    d = float(np.linalg.norm(np.asarray(point[:2], float) - np.asarray(start_xy[:2], float)))
    return (d - radius - FRONT - AHEAD) / v_max()


def route_point(pts, s):
    """(point (2,), unit tangent (2,)) at arc length ``s`` m along the polyline ``pts``."""
    pts = np.asarray(pts, float)
    for k in range(len(pts) - 1):
        a, b = pts[k], pts[k + 1]
        L = float(np.linalg.norm(b - a))
        if s <= L or k == len(pts) - 2:
            t = (b - a) / max(L, 1e-9)
            return a + t * min(max(s, 0.0), L), t
        s -= L
    return pts[-1], np.array([1.0, 0.0])


def route_length(pts) -> float:
    """Length (m) of the polyline ``pts``."""
    return float(np.linalg.norm(np.diff(np.asarray(pts, float), axis=0), axis=1).sum())


def route(gp) -> np.ndarray:
    """The base route (K, 2) the changes of ``gp`` are placed on.

    The shortest path of the base's footprint centre through the room's free cells
    (:func:`wbmp.bench.families.shortest_route`: planner-independent, deterministic);
    the room's construction corridor when there is none. Which one is recorded in
    ``gp.info["route_source"]``.
    """
    W, H = gp.info["room"]
    start = gp.data["start"]["base"]
    pts = shortest_route(gp.data["world"]["obstacles"], W, H, start, gp.approach[0])
    if pts is not None:
        gp.info["route_source"] = "shortest free route"
        return pts
    gp.info["route_source"] = "construction corridor"
    return np.asarray(gp.info["corridor"], float)


def _box_at(rng, p, name, size=None):
    size = size or (rng.uniform(0.3, 0.5), rng.uniform(0.3, 0.5), rng.uniform(0.4, 0.8))
    return {"name": name, **g.box(size, (p[0], p[1], size[2] / 2), rng.uniform(-math.pi, math.pi))}


def _radius(ob) -> float:
    if ob["type"] != "box":
        return float(ob["radius"])
    return float(np.hypot(*ob["size"][:2]) / 2)


def _time(rng, start, point, radius, earliest=EARLIEST):
    """An event time in [max(earliest, t_max / 2), t_max] (t_max: :func:`latest_time`),
    or None when ``t_max < earliest``."""
    t_max = latest_time(start, point, radius)
    if t_max < earliest:
        return None
    return math.floor(100 * float(rng.uniform(max(earliest, 0.5 * t_max), t_max))) / 100


def _finish(gp, family, seed, index, events, twin_obstacles, changes, note, expect=None):
    data = copy.deepcopy(gp.data)
    data["name"] = f"{family}_s{seed}_{index:03d}"
    data["world"]["sensing"] = {"mode": "exact", "rate": 5.0}
    data["world"]["events"] = events
    if expect is not None:
        data["expect"] = expect
    twin = copy.deepcopy(data)
    twin["world"]["obstacles"] = twin_obstacles
    twin["world"].pop("events")
    twin.pop("expect", None)
    twin["name"] = data["name"] + "_twin"
    when = "; ".join(
        f"{c['what']} at t = {c['at']} s, >= {c['ahead_m']:.2f} m ahead" for c in changes
    )
    header = (
        f"# wbmp bench --fresh --dynamic, family {family} (seed {seed}, index {index}): {note}\n"
        f"# {when} (route bound: distance from the start less v_max t).\n"
        + gp.header.replace("# wbmp bench", "# base room: wbmp bench")
    )
    info = dict(gp.info, family=family, changes=changes, twin=twin, expect=expect)
    return g.GeneratedProblem(data["name"], data, header, gp.approach, gp.kind, info)


def _change(what, at, point, radius, start):
    ahead = float(np.linalg.norm(np.asarray(point) - np.asarray(start[:2]))) - radius - FRONT
    ahead -= v_max() * at
    return {
        "what": what,
        "at": at,
        "point": [round(float(v), 3) for v in point[:2]],
        "radius": round(radius, 3),
        "ahead_m": round(ahead, 3),
    }


# --------------------------------------------------------------------------- families
def approach_box(seed, index, out_dir=None):
    """A box on the final approach, where the reserved base pose was."""
    rng = np.random.default_rng([int(seed), int(index), 201])
    for k in range(TRIES):
        gp = family_room("approach_box", seed, index, k, kinect=False)
        a_c, _, a_yaw = gp.approach
        pts = route(gp)
        p = pts[-1] + np.array([math.cos(a_yaw), math.sin(a_yaw)]) * rng.uniform(-0.2, 0.2)
        box = _box_at(rng, p, "dropped_box")
        start = gp.data["start"]["base"]
        t = _time(rng, start, p, _radius(box))
        if t is None:
            continue
        obs = gp.data["world"]["obstacles"]
        ch = [_change("box on the final approach", t, p, _radius(box), start)]
        ev = [{"at": t, "add": box}]
        return _finish(gp, "approach_box", seed, index, ev, obs + [box], ch, "box on the approach")
    return None


def two_boxes(seed, index, out_dir=None):
    """Two boxes put down on the route at different times."""
    rng = np.random.default_rng([int(seed), int(index), 202])
    for k in range(TRIES):
        gp = family_room("two_boxes", seed, index, k, kinect=False)
        pts, start = route(gp), gp.data["start"]["base"]
        L = route_length(pts)
        s1, s2 = rng.uniform(0.45, 0.6) * L, rng.uniform(0.75, 0.9) * L
        if s2 - s1 < 1.0:
            continue
        boxes, changes = [], []
        for s, nm in ((s1, "first_box"), (s2, "second_box")):
            p, tng = route_point(pts, s)
            p = p + np.array([-tng[1], tng[0]]) * rng.uniform(-0.15, 0.15)
            boxes.append((p, _box_at(rng, p, nm)))
        t1 = _time(rng, start, boxes[0][0], _radius(boxes[0][1]), earliest=0.3)
        t2_max = latest_time(start, boxes[1][0], _radius(boxes[1][1]))
        if t1 is None or t2_max < t1 + 0.3:
            continue
        t2 = math.floor(100 * float(rng.uniform(t1 + 0.3, t2_max))) / 100
        ev = [{"at": t1, "add": boxes[0][1]}, {"at": t2, "add": boxes[1][1]}]
        for (p, b), t in zip(boxes, (t1, t2), strict=True):
            changes.append(_change(f"box {b['name']}", t, p, _radius(b), start))
        obs = gp.data["world"]["obstacles"] + [b for _, b in boxes]
        return _finish(gp, "two_boxes", seed, index, ev, obs, changes, "two boxes on the route")
    return None


def moved_obstacle(seed, index, out_dir=None):
    """An obstacle of the clutter moved onto the route."""
    rng = np.random.default_rng([int(seed), int(index), 203])
    for k in range(TRIES):
        gp = family_room("moved_obstacle", seed, index, k, kinect=False)
        obs = copy.deepcopy(gp.data["world"]["obstacles"])
        t1 = gp.info["target_obstacles"][1]
        movable = [
            i
            for i in range(t1, len(obs))
            if obs[i]["type"] == "cylinder"
            or (max(obs[i]["size"][:2]) <= 1.0 and obs[i]["pose"][2] - obs[i]["size"][2] / 2 < 0.05)
        ]
        if not movable:
            continue
        i = int(movable[int(rng.integers(len(movable)))])
        pts, start = route(gp), gp.data["start"]["base"]
        p, tng = route_point(pts, rng.uniform(0.55, 0.85) * route_length(pts))
        p = p + np.array([-tng[1], tng[0]]) * rng.uniform(-0.15, 0.15)
        obs[i]["name"] = "moved_obstacle"
        pose = [g.rnd(p[0]), g.rnd(p[1]), *obs[i]["pose"][2:]]
        t = _time(rng, start, p, _radius(obs[i]))
        if t is None:
            continue
        after = dict(copy.deepcopy(obs[i]), name="moved_obstacle_after", pose=pose)
        ch = [_change(f"{obs[i]['type']} moved onto the route", t, p, _radius(obs[i]), start)]
        ev = [{"at": t, "move": {"name": "moved_obstacle", "pose": pose}}]
        gp.data["world"]["obstacles"] = obs
        note = f"clutter {obs[i]['type']} moved onto the route"
        return _finish(gp, "moved_obstacle", seed, index, ev, obs + [after], ch, note)
    return None


def obstacle_removed(seed, index, out_dir=None):
    """A box standing on the route is taken away."""
    rng = np.random.default_rng([int(seed), int(index), 206])
    for k in range(TRIES):
        gp = family_room("obstacle_removed", seed, index, k, kinect=False)
        pts, start = route(gp), gp.data["start"]["base"]
        p, _ = route_point(pts, rng.uniform(0.5, 0.75) * route_length(pts))
        size = (rng.uniform(0.5, 0.8), rng.uniform(0.3, 0.5), rng.uniform(0.8, 1.2))
        box = _box_at(rng, p, "blocker", size)
        t = _time(rng, start, p, _radius(box))
        if t is None:
            continue
        obs = gp.data["world"]["obstacles"] + [box]
        gp.data["world"]["obstacles"] = obs
        ch = [_change("box removed", t, p, _radius(box), start)]
        ev = [{"at": t, "remove": "blocker"}]
        return _finish(
            gp, "obstacle_removed", seed, index, ev, obs, ch, "a box on the route removed"
        )
    return None


def _door_room(family, seed, index, rng):
    for k in range(TRIES):
        gp = add_door(family_room(family, seed, index, k, kinect=False), rng)
        if gp is not None:
            gp.data["world"]["sensing"] = {"mode": "exact"}
            return gp
    return None


def _door_arc(gp, pts) -> float:
    """Arc length (m) along the route ``pts`` of its point nearest the door."""
    pts = np.asarray(pts, float)
    door = np.asarray(gp.info["door"]["point"], float)
    best, s0 = (np.inf, 0.0), 0.0
    for a, b in zip(pts[:-1], pts[1:], strict=False):
        L = float(np.linalg.norm(b - a))
        u = float(np.clip((door - a) @ (b - a) / max(L * L, 1e-12), 0, 1))
        d = float(np.linalg.norm(a + u * (b - a) - door))
        best = min(best, (d, s0 + u * L))
        s0 += L
    return best[1]


def box_past_door(seed, index, out_dir=None):
    """A box put down just past the door."""
    rng = np.random.default_rng([int(seed), int(index), 204])
    for j in range(6):
        gp = _door_room("box_past_door", seed, 1000 * j + index, rng)
        if gp is None:
            continue
        pts, start = route(gp), gp.data["start"]["base"]
        s = _door_arc(gp, pts) + rng.uniform(1.0, 1.4)
        if s > route_length(pts) - 0.5:
            continue
        p, tng = route_point(pts, s)
        side = float(rng.choice([-1.0, 1.0]))
        p = p + np.array([-tng[1], tng[0]]) * side * rng.uniform(0.25, 0.45)
        box = _box_at(rng, p, "dropped_box")
        t = _time(rng, start, p, _radius(box))
        if t is None:
            continue
        ch = [_change("box past the door", t, p, _radius(box), start)]
        obs = gp.data["world"]["obstacles"]
        ev = [{"at": t, "add": box}]
        d = gp.info["door"]
        note = f"door {d['width']:.2f} m wide, a box {s - _door_arc(gp, pts):.2f} m past it"
        return _finish(gp, "box_past_door", seed, index, ev, obs + [box], ch, note)
    return None


def door_closes(seed, index, out_dir=None):
    """The door closes: expected outcome ``unreachable_goal``, the robot stopped safely."""
    rng = np.random.default_rng([int(seed), int(index), 205])
    for j in range(6):
        gp = _door_room("door_closes", seed, 1000 * j + index, rng)
        if gp is None:
            continue
        d, start = gp.info["door"], gp.data["start"]["base"]
        size = (
            (g.WALL_T, d["width"], g.WALL_H) if d["axis"] == 0 else (d["width"], g.WALL_T, g.WALL_H)
        )
        leaf = {"name": "door_leaf", **g.box(size, (*d["point"], g.WALL_H / 2))}
        t = _time(rng, start, d["point"], d["width"] / 2)
        if t is None:
            continue
        obs = gp.data["world"]["obstacles"]
        W, H = gp.info["room"]
        if connected(obs + [leaf], W, H, start, gp.approach[0]):
            continue  # not sealed: the leaf must cut the goal side off
        ch = [_change("door closes", t, d["point"], d["width"] / 2, start)]
        ev = [{"at": t, "add": leaf}]
        note = f"the door ({d['width']:.2f} m) closes; expected: stop safely, unreachable_goal"
        out = _finish(
            gp, "door_closes", seed, index, ev, obs + [leaf], ch, note, "unreachable_goal"
        )
        out.info["twin"] = copy.deepcopy(out.data)  # the witness: the problem at t = 0
        out.info["twin"]["world"].pop("events")
        out.info["twin"].pop("expect")
        out.info["sealed"] = True
        return out
    return None
