"""Whole scenes: robot, occupancy map, obstacles, clouds, target, paths, animation.

Public entry points (re-exported by :mod:`wbmp.viz`): :func:`build_scene`,
:func:`scene_html`, :func:`save_html`, :func:`show`. Inputs are duck-typed so
that plain arrays work as well as the real ``World`` / ``Solution`` classes.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbmp.errors import InputError, require
from wbmp.robot import load_robot
from wbmp.viz import framing, map_geom
from wbmp.viz.animation import robot_animation
from wbmp.viz.robot_geom import RobotGeometry
from wbmp.viz.static import static_visualizer

log = logging.getLogger("wbmp")


@dataclass(frozen=True)
class SceneOptions:
    """How a scene is drawn.

    Attributes
    ----------
    fps : float
        Animation frame rate, 1/s.
    max_frames : int
        Cap on animation frames (long motions get a lower rate).
    voxel_style : {"auto", "cubes", "points"}
        ``auto`` draws cubes while the map has at most ``max_cube_faces`` exposed
        voxel faces (about 160 bytes of HTML each), points (32 bytes per voxel) above.
    max_cube_faces : int
    max_cloud_points : int
        Total points kept over all clouds (seeded subsample).
    primitive_opacity : float
        Alpha of the ground-truth primitives, in (0, 1].
    show_clouds, show_grid : bool
        Draw sensor clouds; keep meshcat's 10 m floor grid and axes.
    background : (3,) floats
        Plain background colour, RGB in [0, 1].
    cut_height : float or None
        Voxels with centres above this height (m) are drawn with ``above_cut_opacity``
        (walls of house maps stay see-through from above); None: all opaque.
    above_cut_opacity : float
    floor : bool
        A light slab at z = 0 over the world bounds.
    ghost_opacity : float
        Alpha of the start and goal robots drawn beside the animated one (0: none).
    robot_rgba : (4,) floats or None
        One colour for the animated robot (None: the URDF colours).
    """

    fps: float = 25.0
    max_frames: int = 2000
    voxel_style: str = "auto"
    max_cube_faces: int = 60000
    max_cloud_points: int = 20000
    primitive_opacity: float = 0.35
    show_clouds: bool = True
    show_grid: bool = False
    background: tuple = (1.0, 1.0, 1.0)
    cut_height: float | None = 1.0
    above_cut_opacity: float = 0.12
    floor: bool = True
    ghost_opacity: float = 0.3
    robot_rgba: tuple | None = None

    def __post_init__(self):
        if self.voxel_style not in ("auto", "cubes", "points"):
            raise InputError(f"voxel_style must be auto, cubes or points, got {self.voxel_style!r}")
        if not self.fps > 0 or self.max_frames < 2:
            raise InputError("need fps > 0 and max_frames >= 2")
        if not 0 < self.primitive_opacity <= 1:
            raise InputError(f"primitive_opacity must be in (0, 1], got {self.primitive_opacity}")
        for name in ("above_cut_opacity", "ghost_opacity"):
            if not 0 <= getattr(self, name) <= 1:
                raise InputError(f"{name} must be in [0, 1], got {getattr(self, name)}")


@dataclass
class MapData:
    """Drawable world content: voxel centres (N, 3) m, voxel edge m, primitives, clouds, bounds."""

    voxels: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    resolution: float = 0.05
    primitives: list = field(default_factory=list)
    clouds: list = field(default_factory=list)
    bounds: np.ndarray | None = None


def _cloud_array(c):
    for name in ("points", "xyz", "world_points"):
        if hasattr(c, name):
            return np.asarray(getattr(c, name), float).reshape(-1, 3)
    return np.asarray(c, float).reshape(-1, 3)


def map_data(world=None, *, voxels=None, resolution=None, primitives=None, clouds=None) -> MapData:
    """Collect drawable map content from a ``World`` (or ``None``) and/or plain arrays.

    Keyword arguments override what ``world`` provides. ``world`` may carry
    ``grid`` (an ``OccupancyGrid``: occupied voxels via ``occupied_mask()``),
    ``resolution``, ``primitives``, ``clouds`` (arrays (N, 3) or objects with
    ``points``) and ``bounds`` (2, 3).
    """
    md = MapData()
    if world is not None:
        grid = getattr(world, "grid", None)
        if grid is not None:
            mask = grid.occupied_mask()
            md.voxels = grid.centres(np.argwhere(mask))
            md.resolution = float(grid.resolution)
        if getattr(world, "resolution", None) is not None:
            md.resolution = float(world.resolution)
        md.primitives = list(getattr(world, "primitives", None) or [])
        md.clouds = [_cloud_array(c) for c in (getattr(world, "clouds", None) or [])]
        b = getattr(world, "bounds", None)
        md.bounds = None if b is None else np.asarray(b, float).reshape(2, 3)
    if voxels is not None:
        md.voxels = np.asarray(voxels, float).reshape(-1, 3)
    if resolution is not None:
        md.resolution = float(resolution)
    if primitives is not None:
        md.primitives = list(primitives)
    if clouds is not None:
        md.clouds = [_cloud_array(c) for c in clouds]
    return md


def _solution_motion(solution):
    """(t (M,), q (M, 9)) to animate, or None."""
    if solution is None:
        return None
    tr = getattr(solution, "trajectory", None)
    if tr is not None and len(np.asarray(tr.t)) >= 2:
        return np.asarray(tr.t, float), np.asarray(tr.q, float)
    path = getattr(solution, "path", None)
    if path is not None and len(np.asarray(path.q)) >= 2:
        q = np.asarray(path.q, float)
        return 0.1 * np.arange(len(q)), q  # no timing: 0.1 s per knot
    return None


def scene_bounds(md: MapData, extra_points=()) -> np.ndarray:
    """(2, 3) box around what is drawn (voxels, primitives, robot, paths), m.

    The map's ``bounds`` are used only when nothing else is drawn, so that a
    large, mostly empty room does not push the camera away from the action.
    """
    pts = [np.asarray(p, float).reshape(-1, 3) for p in extra_points]
    if len(md.voxels):
        pts.append(md.voxels)
    for prim in md.primitives:
        c = np.asarray(prim.T, float)[:3, 3]
        r = float(np.max(getattr(prim, "half_extents", np.zeros(3))))
        pts.append(np.stack([c - r, c + r]))
    pts = [p for p in pts if len(p)]
    if not pts:
        if md.bounds is not None:
            return md.bounds
        pts = [np.zeros((1, 3))]
    allp = np.concatenate(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    lo[2], hi[2] = min(lo[2], 0.0), max(hi[2], 1.5)
    return np.stack([lo - 0.3, hi + 0.3])


def set_camera(vis, bounds, background=(1.0, 1.0, 1.0), show_grid=False, root="wbmp") -> None:
    """Look at the centre of ``bounds`` (2, 3) from the front-left, above; plain background.

    meshcat's orbit controls always turn around the world origin, so the scene
    root ``root`` is shifted by minus the centre (the camera rig stays put).
    The camera sits in ``/Cameras/default/rotated`` (y up): a world offset
    ``(x, y, z)`` is the position ``(x, z, -y)`` there.
    """
    b = np.asarray(bounds, float).reshape(2, 3)
    centre = b.mean(axis=0)
    centre[2] = min(centre[2], 0.5)
    ext = b[1] - b[0]
    span = max(float(np.linalg.norm(ext[:2])), 1.5)
    offset = 0.55 * np.array([-0.35 * span, -0.5 * span, 0.42 * span])
    framing.place_camera(vis, centre, offset, root)
    vis["/Background"].set_property("top_color", list(map(float, background)))
    vis["/Background"].set_property("bottom_color", list(map(float, background)))
    if not show_grid:
        vis["/Grid"].set_property("visible", False)
        vis["/Axes"].set_property("visible", False)


def build_scene(
    vis,
    solution=None,
    world=None,
    robot=None,
    q=None,
    *,
    voxels=None,
    resolution=None,
    primitives=None,
    clouds=None,
    draw_robot=True,
    options: SceneOptions | None = None,
) -> dict:
    """Draw a complete scene into ``vis`` (a ``meshcat.Visualizer``, live or static).

    Parameters
    ----------
    vis : meshcat.Visualizer
    solution : wbmp.solution.Solution, optional
        Trajectory (animated), path (base route and tool path lines), target.
    world : wbmp.perception.World, optional
        Occupancy grid, primitives, clouds, bounds; see :func:`map_data`.
    robot : wbmp.robot.Robot, optional
        Loaded with ``load_robot()`` when needed and not given.
    q : (9,) array, optional
        Robot configuration shown when there is no animation (default: the
        solution's first sample, else ``robot.home()``).
    voxels, resolution, primitives, clouds
        Plain-data overrides of the world content.
    draw_robot : bool
    options : SceneOptions

    Returns
    -------
    dict
        Counts and seconds spent: ``voxels``, ``voxel_style``, ``primitives``,
        ``cloud_points``, ``robot_parts``, ``frames``, ``seconds``.
    """
    opts = options or SceneOptions()
    t0 = time.perf_counter()
    md = map_data(world, voxels=voxels, resolution=resolution, primitives=primitives, clouds=clouds)
    info = {"voxels": len(md.voxels), "voxel_style": None, "primitives": 0, "cloud_points": 0}
    vis["wbmp"].delete()

    if len(md.voxels):
        info["voxel_style"] = map_geom.draw_voxels(
            vis, md.voxels, md.resolution, md.bounds, opts.voxel_style, opts.max_cube_faces,
            opts.cut_height, opts.above_cut_opacity,
        )  # fmt: skip
    if opts.floor and (md.bounds is not None or len(md.voxels)):
        floor = md.bounds if md.bounds is not None else scene_bounds(md)
        framing.draw_floor(vis, floor)
    info["primitives"] = map_geom.draw_primitives(
        vis, md.primitives, rgba=(0.9, 0.45, 0.1, opts.primitive_opacity)
    )
    if opts.show_clouds and md.clouds:
        per = max(1, opts.max_cloud_points // len(md.clouds))
        for i, c in enumerate(md.clouds):
            p = map_geom.cloud_points(c, per, seed=i)
            if len(p):
                col = np.tile([[0.35, 0.35, 0.4]], (len(p), 1)).astype(np.float32)
                obj = map_geom.g.PointCloud(p.T.astype(np.float32), col.T, size=0.01)
                vis[f"wbmp/clouds/cloud_{i}"].set_object(obj)
                info["cloud_points"] += len(p)

    motion = _solution_motion(solution)
    extra = []
    rg = None
    if draw_robot:
        if robot is None:
            robot = load_robot()
        rg = RobotGeometry(robot, rgba=opts.robot_rgba)
        info["robot_parts"] = rg.draw(vis)
        if q is None:
            q = motion[1][0] if motion is not None else framing.start_of(solution, robot)
        rg.set_configuration(vis, q)
        extra.append(np.asarray(q, float)[None, :3] * [1, 1, 0])
        if motion is not None and opts.ghost_opacity > 0:
            ghosts = {"start": motion[1][0], "goal": motion[1][-1]}
            framing.draw_ghosts(vis, robot, ghosts, opts.ghost_opacity)

    target = None
    if solution is not None:
        path_q = np.asarray(getattr(getattr(solution, "path", None), "q", np.zeros((0, 9))))
        route_q = motion[1] if motion is not None else path_q
        if len(route_q) >= 2:
            route = np.column_stack([route_q[:, 0], route_q[:, 1], np.full(len(route_q), 0.01)])
            vis["wbmp/route/base"].set_object(map_geom.polyline(route, 0x1F5FBF))
            extra.append(route)
            if robot is not None:
                tool = np.array([robot.tool_pose(qk)[:3, 3] for qk in route_q])
                vis["wbmp/route/tool"].set_object(map_geom.polyline(tool, 0xC02060))
        ee = getattr(solution, "end_effector", None)
        target = getattr(ee, "target", None)
        if target is None and motion is None:  # no motion: still show where it had to reach
            target = framing.goal_target(solution)
        if target is not None and len(np.asarray(target).reshape(-1)) >= 3:
            map_geom.target_marker(vis, target)
            extra.append(np.asarray(target, float).reshape(-1)[None, :3])
        else:
            target = None

    info["frames"] = 0
    if rg is not None and motion is not None:
        anim, ainfo = robot_animation(vis, rg, *motion, fps=opts.fps, max_frames=opts.max_frames)
        vis.set_animation(anim, play=True, repetitions=1)
        info["frames"] = ainfo["frames"]

    set_camera(vis, scene_bounds(md, extra), opts.background, opts.show_grid)
    if rg is not None:  # look at the robot, its route and the target, not the whole map
        route_q = motion[1] if motion is not None else None
        route = (
            None if route_q is None else np.column_stack([route_q[:, :2], np.zeros(len(route_q))])
        )
        pts = framing.interest_points(robot, route_q, q, route, target)
        cut = np.inf if opts.cut_height is None else opts.cut_height
        opaque = md.voxels[md.voxels[:, 2] <= cut] if len(md.voxels) else md.voxels
        along = None if route_q is None else route_q[-1, :2] - route_q[0, :2]
        framing.frame_camera(vis, pts, framing.view_direction(pts, opaque, along))
    info["seconds"] = time.perf_counter() - t0
    log.debug("viz: scene built %s", info)
    return info


def scene_html(world=None, q=None, robot=None, solution=None, **kwargs) -> str:
    """Self-contained HTML (str) of a scene; with only ``world`` a map-only view.

    ``kwargs`` go to :func:`build_scene` (``voxels``, ``resolution``,
    ``primitives``, ``clouds``, ``draw_robot``, ``options``). The robot is
    drawn only when ``robot``, ``q`` or ``solution`` is given, unless
    ``draw_robot`` says otherwise.
    """
    kwargs.setdefault("draw_robot", robot is not None or q is not None or solution is not None)
    vis = static_visualizer()
    build_scene(vis, solution, world, robot, q, **kwargs)
    return vis.static_html()


def save_html(solution, world, path, robot=None, **kwargs) -> Path:
    """Write the scene of ``solution`` in ``world`` as one offline HTML file; returns the path."""
    path = Path(path)
    t0 = time.perf_counter()
    html = scene_html(world, robot=robot, solution=solution, draw_robot=True, **kwargs)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(html, encoding="utf-8")
    log.info("viz: wrote %s (%.1f MB, %.2f s)", path, len(html) / 1e6, time.perf_counter() - t0)
    return path


def show(solution=None, world=None, robot=None, vis=None, height: int = 500, **kwargs):
    """Show a scene in Jupyter (or in a live viewer).

    With ``vis`` (a ``meshcat.Visualizer``, e.g. from :func:`wbmp.viz.server.LocalServer`)
    the scene is built there and ``vis`` is returned (display ``vis.jupyter_cell()``).
    Without, the static HTML is embedded in an ``<iframe srcdoc>`` and an
    ``IPython.display.HTML`` object is returned: it needs no server and
    survives in a saved notebook.
    """
    if vis is not None:
        build_scene(vis, solution, world, robot, **kwargs)
        return vis

    HTML = require("IPython.display").HTML

    html = scene_html(world, robot=robot, solution=solution, draw_robot=True, **kwargs)
    srcdoc = html.replace("&", "&amp;").replace('"', "&quot;")
    return HTML(
        f'<div style="height: {int(height)}px; width: 100%; resize: both; overflow: hidden">'
        f'<iframe srcdoc="{srcdoc}" style="width: 100%; height: 100%; border: none"></iframe></div>'
    )
