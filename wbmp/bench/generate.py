"""Procedural benchmark problems that are feasible by construction.

One problem per room (6 x 5 to 10 x 8 m, thin 2 m walls inside ``world.bounds``).
Each room holds one *target* piece of furniture (a free-standing table, or a
shelf against a wall with the target inside a compartment), clutter (more
tables, pillars, cabinets, shelves) and a start pose across the room.

"Feasible by construction" means:

* an *approach area* of ``APPROACH_SIZE`` (1.4 m along the edge x 1.1 m out) is
  reserved in front of the edge the target is reached over, and nothing is
  placed in it;
* a *corridor* ``CORRIDOR_WIDTH`` (1.2 m) wide (straight, or an L of two
  axis-aligned legs) from the start to the approach area is reserved, and a disc
  around the start as well;
* the base's 2-D costmap of a rasterisation of all primitives
  (:class:`wbmp.perception.costmap.BaseCostmap`) must show the start footprint clear
  and the start and the approach-area centre in one free component of cells where
  the base's inscribed circle fits (:func:`wbmp.perception.costmap.free_components`);
  otherwise the room is drawn again (same generator, so still deterministic).

Targets are 0.1-0.3 m inside a table edge, 0.14-0.2 m above its top (some with
the tool's z axis over the table, tilted 20-45 deg down), or 0.10-0.15 m deep
in a shelf compartment with a 0.4 m opening at 0.9-1.1 m (some with the tool's
z axis horizontal into the shelf). About a third of the rooms use simulated
Kinect sensing with 2-3 views along the corridor, facing the target; the others
are exact.

Everything is drawn from ``numpy.random.default_rng([seed, index])``, so a given
(seed, index) always gives the same problem, independent of how many are made.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from scipy import ndimage

from wbmp.perception.costmap import BaseCostmap, footprint_clearance, free_components
from wbmp.transforms import matrix_to_quat_wxyz, rot_y, rot_z

RESOLUTION = 0.05
WALL_T = 0.10
WALL_H = 2.0
#: approach area (along the edge, away from the edge), m
APPROACH_SIZE = (1.4, 1.1)
CORRIDOR_WIDTH = 1.2
#: radius of the reserved disc around the start, m
START_RADIUS = 0.8
#: half-width of the base plus half the default clearance (the planner's component test), m
INSCRIBED = 0.34 + 0.025
#: base footprint circles (x, y, r) in base_link: the outline of the 1.025 x 0.68 m box
_FX, _FY = np.linspace(-0.44, 0.585, 12), np.linspace(-0.34, 0.34, 8)
FOOTPRINT = np.array(
    [(x, s * 0.34, 0.06) for x in _FX for s in (-1, 1)]
    + [(s, y, 0.06) for y in _FY for s in (-0.44, 0.585)]
)
FOOTPRINT_CENTRE_X = 0.0725
MAX_ATTEMPTS = 200
#: shelf panel and board thickness, m (> RESOLUTION: a voxel centre always falls inside)
PANEL = 0.06
_PLURAL = {"table": "tables", "pillar": "pillars", "box": "boxes", "shelf": "shelves"}
#: footprint clearance required at a simulated Kinect view, m
VIEW_CLEARANCE = 0.25


@dataclass
class GeneratedProblem:
    """One generated problem.

    Attributes
    ----------
    name : str
    data : dict
        The problem as it is written to YAML (docs/design.md §3).
    header : str
        Comment lines for the top of the file.
    approach : tuple
        (centre (2,), size (2,), yaw) of the reserved approach area, m / rad.
    kind : str
        "table" or "shelf".
    """

    name: str
    data: dict
    header: str
    approach: tuple
    kind: str
    info: dict = field(default_factory=dict)

    def to_yaml(self) -> str:
        """The file text: header comment then the YAML document."""
        body = yaml.safe_dump(self.data, sort_keys=False, default_flow_style=None, width=100)
        return self.header + body


# --------------------------------------------------------------------------- raster
class Raster:
    """Boolean floor raster over [0, W] x [0, H] with cells of RESOLUTION m."""

    def __init__(self, width, height):
        self.nx, self.ny = round(width / RESOLUTION), round(height / RESOLUTION)
        self.xc = (np.arange(self.nx) + 0.5) * RESOLUTION
        self.yc = (np.arange(self.ny) + 0.5) * RESOLUTION
        self.X, self.Y = np.meshgrid(self.xc, self.yc, indexing="ij")

    def rect(self, centre, size, yaw, grow=0.0):
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = self.X - centre[0], self.Y - centre[1]
        u, v = c * dx + s * dy, -s * dx + c * dy
        return (np.abs(u) <= size[0] / 2 + grow) & (np.abs(v) <= size[1] / 2 + grow)

    def disc(self, centre, radius):
        return (self.X - centre[0]) ** 2 + (self.Y - centre[1]) ** 2 <= radius**2

    def segment(self, a, b, half_width):
        a, b = np.asarray(a, float), np.asarray(b, float)
        d = b - a
        L2 = float(d @ d) or 1e-12
        t = np.clip(((self.X - a[0]) * d[0] + (self.Y - a[1]) * d[1]) / L2, 0, 1)
        px, py = a[0] + t * d[0], a[1] + t * d[1]
        return (self.X - px) ** 2 + (self.Y - py) ** 2 <= half_width**2


def box(size, xyz, yaw=0.0):
    q = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
    return {"type": "box", "size": [rnd(v) for v in size], "pose": [rnd(v) for v in xyz] + rquat(q)}


def cyl(radius, height, xy):
    return {
        "type": "cylinder",
        "radius": rnd(radius),
        "height": rnd(height),
        "pose": [rnd(xy[0]), rnd(xy[1]), rnd(height / 2), 1.0, 0.0, 0.0, 0.0],
    }


def rnd(v, nd=3):
    return float(round(float(v), nd)) + 0.0


def rquat(q):
    q = np.asarray(q, float)
    q = q / np.linalg.norm(q)
    return [float(round(v, 7)) + 0.0 for v in q]


def footprint_of(ob, raster):
    """Floor cells of a primitive dict that reaches into the base band (z < 0.5 m)."""
    p = ob["pose"]
    if ob["type"] == "cylinder":
        return raster.disc(p[:2], ob["radius"])
    z0 = p[2] - ob["size"][2] / 2
    if z0 > 0.5:
        return np.zeros_like(raster.X, bool)
    yaw = 2 * math.atan2(p[6], p[3])
    return raster.rect(p[:2], ob["size"][:2], yaw)


def walls(W, H):
    t, h = WALL_T, WALL_H
    return [
        box((W, t, h), (W / 2, t / 2, h / 2)),
        box((W, t, h), (W / 2, H - t / 2, h / 2)),
        box((t, H, h), (t / 2, H / 2, h / 2)),
        box((t, H, h), (W - t / 2, H / 2, h / 2)),
    ]


# --------------------------------------------------------------------------- furniture
def table(rng, W, H):
    size = (rng.uniform(1.0, 1.6), rng.uniform(0.6, 0.9), rng.uniform(0.72, 0.75))
    yaw = float(rng.choice([0.0, math.pi / 2])) if rng.random() < 0.7 else rng.uniform(0, math.pi)
    m = 0.5 + max(size[:2]) / 2
    c = (rng.uniform(m, W - m), rng.uniform(m, H - m))
    return c, size, yaw


def table_obstacle(c, size, yaw):
    return box(size, (c[0], c[1], size[2] / 2), yaw)


def table_edges(c, size, yaw):
    """(midpoint, outward normal, tangent, edge length) of the 4 table edges."""
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    out = []
    for n_loc, half, length in (
        ((1, 0), size[0] / 2, size[1]),
        ((-1, 0), size[0] / 2, size[1]),
        ((0, 1), size[1] / 2, size[0]),
        ((0, -1), size[1] / 2, size[0]),
    ):
        n = R @ np.array(n_loc, float)
        t = np.array([-n[1], n[0]])
        out.append((np.asarray(c) + n * half, n, t, length))
    return out


def wall_frame(side, W, H, along):
    """Point on the inner wall face, inward normal and tangent for wall ``side`` (0..3)."""
    t = WALL_T
    if side == 0:
        return np.array([along, t]), np.array([0.0, 1.0])
    if side == 1:
        return np.array([along, H - t]), np.array([0.0, -1.0])
    if side == 2:
        return np.array([t, along]), np.array([1.0, 0.0])
    return np.array([W - t, along]), np.array([-1.0, 0.0])


def shelf(rng, W, H, side=None, target_height=None):
    """A shelf against a wall: (obstacles, centre, normal, tangent, width, depth, compartment)."""
    side = int(rng.integers(4)) if side is None else side
    w, dp, hs = rng.uniform(0.85, 1.2), rng.uniform(0.35, 0.45), rng.uniform(1.6, 1.9)
    wall_len = W if side < 2 else H
    along = rng.uniform(0.4 + w / 2, wall_len - 0.4 - w / 2)
    p, n = wall_frame(side, W, H, along)
    tng = np.array([-n[1], n[0]])
    c = p + n * (dp / 2 + 0.01)
    yaw = math.atan2(n[1], n[0])  # local x = inward normal, local y = tangent
    h_t = rng.uniform(0.9, 1.1) if target_height is None else target_height
    lo, hi = h_t - 0.2, h_t + 0.2  # compartment opening
    T = PANEL  # panels and boards at least one voxel thick, so exact voxelisation keeps them
    obs = [
        box((dp, T, hs), (*(c + tng * (w / 2 - T / 2)), hs / 2), yaw),
        box((dp, T, hs), (*(c - tng * (w / 2 - T / 2)), hs / 2), yaw),
        box((T, w, hs), (*(c - n * (dp / 2 - T / 2)), hs / 2), yaw),
        box((dp, w, T), (*c, T / 2), yaw),
        box((dp, w, T), (*c, lo - T / 2), yaw),
        box((dp, w, T), (*c, hi + T / 2), yaw),
        box((dp, w, T), (*c, hs - T / 2), yaw),
    ]
    if lo - 0.05 > 0.6:
        obs.append(box((dp, w, T), (*c, (lo + 0.05) / 2), yaw))
    return obs, c, n, tng, w, dp, (lo, hi)


# --------------------------------------------------------------------------- one room
def _attempt(rng, seed, index, kind, oriented, kinect):
    W = float(rng.choice(np.arange(6.0, 10.01, 0.5)))
    H = float(rng.choice(np.arange(5.0, min(W, 8.0) + 0.01, 0.5)))
    ras = Raster(W, H)
    obstacles = walls(W, H)
    interior = ras.rect((W / 2, H / 2), (W - 2 * WALL_T, H - 2 * WALL_T), 0.0)
    orient = None
    if kind == "table":
        c, size, yaw = table(rng, W, H)
        target_obs = [table_obstacle(c, size, yaw)]
        edges = table_edges(c, size, yaw)
        order = rng.permutation(4)
        edge = None
        for k in order:
            m, n, t, L = edges[k]
            ac = m + n * (APPROACH_SIZE[1] / 2 + 0.02)
            a_yaw = math.atan2(t[1], t[0])
            if (ras.rect(ac, APPROACH_SIZE, a_yaw) & ~interior).any():
                continue
            edge = (m, n, t, L)
            break
        if edge is None:
            return None
        m, n, t, L = edge
        u = rng.uniform(-(L / 2 - 0.2), L / 2 - 0.2)
        d_in = rng.uniform(0.1, 0.3)
        xy = m + t * u - n * d_in
        z = size[2] + rng.uniform(0.14, 0.2)
        if oriented:
            # tool z over the table, tilted down by 20-45 deg (a top-down tool is at the
            # edge of this arm's workspace at table height; roll 180 deg keeps the wrist in range)
            tilt = rng.uniform(math.radians(20), math.radians(45))
            R = rot_z(math.atan2(-n[1], -n[0])) @ rot_y(math.pi / 2 + tilt) @ rot_z(math.pi)
            orient = matrix_to_quat_wxyz(R)
        desc = (
            f"table {size[0]:.2f} x {size[1]:.2f} x {size[2]:.2f} m,"
            f" target {d_in:.2f} m inside its edge"
        )
    else:
        target_obs, c, n, t, w, dp, (lo, hi) = shelf(rng, W, H)
        m = c + n * dp / 2
        u = rng.uniform(-(w / 2 - PANEL - 0.22), w / 2 - PANEL - 0.22)
        d_in = rng.uniform(0.10, 0.15)
        xy = m + t * u - n * d_in
        z = 0.5 * (lo + hi)
        if oriented:
            R = rot_z(math.atan2(-n[1], -n[0])) @ rot_y(math.pi / 2)
            orient = matrix_to_quat_wxyz(R)
        desc = f"shelf {w:.2f} m wide, compartment {lo:.2f}-{hi:.2f} m, target {d_in:.2f} m deep"
    a_centre = m + t * u + n * (APPROACH_SIZE[1] / 2 + 0.02)
    a_yaw = math.atan2(t[1], t[0])
    approach = ras.rect(a_centre, APPROACH_SIZE, a_yaw)
    if (approach & ~interior).any():
        return None
    blocked = ~interior
    for ob in target_obs:
        blocked |= footprint_of(ob, ras)
    if (approach & blocked).any():
        return None

    # start: far from the target, inside the room, free
    for _ in range(50):
        s = np.array([rng.uniform(0.9, W - 0.9), rng.uniform(0.9, H - 0.9)])
        if np.linalg.norm(s - a_centre) < 2.5:
            continue
        if (ras.disc(s, START_RADIUS) & blocked).any():
            continue
        break
    else:
        return None
    # corridor: straight or L-shaped, must not cross the target furniture
    legs = [[s, a_centre], [s, (a_centre[0], s[1]), a_centre], [s, (s[0], a_centre[1]), a_centre]]
    rng.shuffle(legs)
    corridor = None
    for pts in legs:
        cm = np.zeros_like(blocked)
        for a, b in zip(pts[:-1], pts[1:], strict=False):
            cm |= ras.segment(a, b, CORRIDOR_WIDTH / 2)
        if not (cm & blocked).any():
            corridor, path = cm, pts
            break
    if corridor is None:
        return None
    reserved = corridor | approach | ras.disc(s, START_RADIUS)
    heading = rng.uniform(-math.pi, math.pi)

    # clutter
    clutter, placed = [], {"table": 0, "pillar": 0, "box": 0, "shelf": 0}
    n_tables, n_pillars, n_boxes = rng.integers(1, 4), rng.integers(0, 3), rng.integers(1, 4)
    n_shelves = rng.integers(0, 2)
    for kind_c, count in (
        ("shelf", n_shelves),
        ("table", n_tables),
        ("pillar", n_pillars),
        ("box", n_boxes),
    ):
        for _ in range(int(count)):
            for _try in range(20):
                if kind_c == "table":
                    obs = [table_obstacle(*table(rng, W, H))]
                elif kind_c == "pillar":
                    r = rng.uniform(0.12, 0.3)
                    obs = [cyl(r, WALL_H, (rng.uniform(0.5, W - 0.5), rng.uniform(0.5, H - 0.5)))]
                elif kind_c == "box":
                    size = (rng.uniform(0.4, 1.0), rng.uniform(0.4, 0.6), rng.uniform(0.45, 1.8))
                    cxy = (rng.uniform(0.5, W - 0.5), rng.uniform(0.5, H - 0.5))
                    obs = [box(size, (*cxy, size[2] / 2), rng.uniform(0, math.pi))]
                else:
                    obs = shelf(rng, W, H)[0]
                fp = np.zeros_like(blocked)
                for ob in obs:
                    fp |= footprint_of(ob, ras)
                grown = dilate(fp, 2)
                if (grown & (reserved | (blocked & interior))).any() or (fp & ~interior).any():
                    continue
                blocked |= fp
                clutter += obs
                placed[kind_c] += 1
                break
    all_obs = obstacles + target_obs + clutter

    # 2-D costmap check (the planner's connectivity test)
    cmap = BaseCostmap.from_blocked(blocked, (0.0, 0.0), RESOLUTION)
    labels = free_components(cmap, INSCRIBED)
    start_pose = np.array([s[0], s[1], heading])
    if footprint_clearance(cmap, FOOTPRINT, start_pose[None])[0] < 0.15:
        return None
    fc = s + FOOTPRINT_CENTRE_X * np.array([math.cos(heading), math.sin(heading)])
    ls = labels[tuple(cmap.cell_of(fc[None])[0])]
    la = labels[tuple(cmap.cell_of(a_centre[None])[0])]
    if ls == 0 or ls != la:
        return None

    target = [rnd(xy[0]), rnd(xy[1]), rnd(z)]
    ee = {"position": target}
    if orient is not None:
        ee["orientation"] = rquat(orient)
        ee["orientation_tolerance"] = 0.05
    if kinect:
        views = [[rnd(s[0]), rnd(s[1]), rnd(math.atan2(xy[1] - s[1], xy[0] - s[0]))]]
        pts = np.array(path, float)
        # 1-2 more views along the corridor, 1.6-2.6 m from the target, facing it
        seg = np.linspace(0, 1, 60)
        line = np.concatenate(
            [a + (b - a) * seg[:, None] for a, b in zip(pts[:-1], pts[1:], strict=False)]
        )
        dist = np.linalg.norm(line - xy, axis=1)
        ok = line[(dist > 1.6) & (dist < 2.6)]
        for p in ok[:: max(1, len(ok) // 2)][: int(rng.integers(1, 3))]:
            view = [rnd(p[0]), rnd(p[1]), rnd(math.atan2(xy[1] - p[1], xy[0] - p[0]))]
            # the robot's own volume is cleared at a view: keep it well away from obstacles
            if footprint_clearance(cmap, FOOTPRINT, np.array([view]))[0] >= VIEW_CLEARANCE:
                views.append(view)
        sensing = {"mode": "kinect", "views": views}
    else:
        sensing = {"mode": "exact"}
    name = f"bench_s{seed}_{index:03d}"
    data = {
        "name": name,
        "robot": "robuter_ulm",
        "start": {"base": [rnd(s[0]), rnd(s[1]), rnd(heading)], "arm": "home"},
        "goal": {"end_effector": ee},
        "world": {
            "bounds": [[0.0, 0.0, 0.0], [W, H, WALL_H]],
            "resolution": RESOLUTION,
            "obstacles": all_obs,
            "sensing": sensing,
            "unknown": "free",
        },
        "options": {"seed": int(index)},
    }
    views_txt = f" with {len(sensing['views'])} views" if kinect else ""
    header = (
        f"# wbmp bench generate --seed {seed}, index {index}: {W:g} x {H:g} m room, {desc}"
        f"{', tool orientation' if orient is not None else ''}; clutter: "
        + ", ".join(f"{v} {_PLURAL[k] if v != 1 else k}" for k, v in placed.items())
        + ";"
        f" sensing {sensing['mode']}"
        f"{views_txt}.\n"
        f"# Reserved free: approach area {APPROACH_SIZE[0]} x {APPROACH_SIZE[1]} m centred at"
        f" ({a_centre[0]:.2f}, {a_centre[1]:.2f}), corridor {CORRIDOR_WIDTH} m wide"
        " from the start.\n"
    )
    info = {
        "corridor": [[rnd(v) for v in p] for p in path],
        "room": (W, H),
        "target_obstacles": (4, 4 + len(target_obs)),
        "table": (c, size, yaw) if kind == "table" else None,
        "edge_normal": [float(v) for v in n],
    }
    approach_t = (a_centre.copy(), np.array(APPROACH_SIZE), a_yaw)
    return GeneratedProblem(name, data, header, approach_t, kind, info)


def dilate(mask, cells):
    return ndimage.binary_dilation(mask, iterations=cells)


def generate_problem(seed: int, index: int) -> GeneratedProblem:
    """The problem number ``index`` of ``seed`` (deterministic).

    Raises
    ------
    RuntimeError
        If no feasible room was drawn in ``MAX_ATTEMPTS`` attempts (does not happen
        with the built-in ranges).
    """
    return generate_room(seed, index)


def generate_room(seed: int, index: int, kind=None, oriented=None, kinect=None):
    """Like :func:`generate_problem`, with the target kind, orientation or sensing forced.

    ``kind`` ("table" / "shelf"), ``oriented`` and ``kinect`` (bool) replace the drawn
    values when given; the draws are made all the same, so with none given this is
    :func:`generate_problem`.
    """
    rng = np.random.default_rng([int(seed), int(index)])
    drawn_kind = "shelf" if rng.random() < 0.35 else "table"
    kind = drawn_kind if kind is None else kind
    drawn_or = bool(rng.random() < (0.5 if kind == "shelf" else 0.3))
    oriented = drawn_or if oriented is None else bool(oriented)
    drawn_k = bool(rng.random() < 0.33)
    kinect = drawn_k if kinect is None else bool(kinect)
    for _ in range(MAX_ATTEMPTS):
        gp = _attempt(rng, seed, index, kind, oriented, kinect)
        if gp is not None:
            return gp
    raise RuntimeError(f"no feasible room for seed {seed}, index {index}")


def generate_problems(n: int, seed: int) -> list[GeneratedProblem]:
    """Problems 0 .. n-1 of ``seed``."""
    return [generate_problem(seed, i) for i in range(int(n))]


def write_problems(problems, out_dir) -> list[Path]:
    """Write each problem to ``out_dir/<name>.yaml``; returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for gp in problems:
        p = out / f"{gp.name}.yaml"
        p.write_text(gp.to_yaml(), encoding="utf-8")
        paths.append(p)
    return paths
