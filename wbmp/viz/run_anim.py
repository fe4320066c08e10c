"""The run page: a run as a meshcat animation, framed on the robot, with what it knew.

The robot follows the commanded motion; obstacles appear, move and disappear at
their event times (each interval of constant scene is a node group the
animation shows only during its interval; obstacles that change are violet). Drawn
with it (:mod:`wbmp.viz.run_layers`):

* the robot's fused map at the end (occupied voxels, coloured by height; above
  ``cut_height`` see-through);
* unseen space, as floor cells: the columns of the base's height band (0.03-0.5 m)
  holding space no sensor had observed at the end, near the base route (translucent
  grey), and the columns where the body entered space before any sensor had
  observed it (translucent yellow);
* the sonar echoes, where the map put them, each group shown from its time on;
* a post at the base pose of every replan, labelled with its time;
* the deepest contact with the true scene, if any: the robot there and the obstacles
  it enters, in red;
* the commanded base route (blue), the tool path, the simulated robot's true base
  path (grey; it departs from the commanded one by the tracking error and the
  odometry drift), and translucent start and goal robots.

The camera is framed as ``wbmp solve --html`` frames a solution
(:mod:`wbmp.viz.framing`): on the robot at the start and the end, its route, the
target, the obstacles that change and the replan posts, from the side with the
fewest map voxels in the way.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.costmap import Z_BAND
from wbmp.planning.pipeline import start_configuration
from wbmp.robot import load_robot
from wbmp.run.stitch import sample_index
from wbmp.run.true_scene import TrueScene
from wbmp.viz import framing, map_geom, run_layers
from wbmp.viz.animation import resample
from wbmp.viz.robot_geom import RobotGeometry
from wbmp.viz.static import static_visualizer


@dataclass(frozen=True)
class RunPageOptions:
    """How the run page is drawn.

    Attributes
    ----------
    fps : float
        Animation frame rate, 1/s.
    robot_rgba : (4,) floats or None
        One colour for the animated robot (None: the URDF colours).
    cut_height : float
        Map voxels above this height (m) are drawn with ``above_cut_opacity``.
    above_cut_opacity : float
    unseen_radius : float
        Unseen floor cells are drawn within this horizontal distance of the base route, m.
    unseen_opacity : float
    max_cube_faces : int
        The map is drawn as cubes up to this many exposed voxel faces (about 120 bytes
        of HTML each), as points (about 32 bytes per voxel) above.
    ghost_opacity : float
        Alpha of the start and goal robots (0: none).
    """

    fps: float = 25.0
    robot_rgba: tuple | None = None
    cut_height: float = 1.0
    above_cut_opacity: float = 0.12
    unseen_radius: float = 0.8
    unseen_opacity: float = 0.3
    max_cube_faces: int = 15000
    ghost_opacity: float = 0.25

    def __post_init__(self):
        if not self.fps > 0:
            raise InputError(f"fps must be > 0, got {self.fps}", field="fps")
        for name in ("above_cut_opacity", "unseen_opacity", "ghost_opacity"):
            if not 0 <= getattr(self, name) <= 1:
                raise InputError(f"{name} must be in [0, 1], got {getattr(self, name)}", field=name)
        if not self.unseen_radius >= 0:
            msg = f"unseen_radius must be >= 0, got {self.unseen_radius}"
            raise InputError(msg, field="unseen_radius")


def save_run_html(result, path, options: RunPageOptions | None = None, fps=None) -> Path:
    """Write the run page of ``result`` (a :class:`wbmp.run.RunResult`) to ``path``; returns it."""
    opts = options or RunPageOptions(**({} if fps is None else {"fps": float(fps)}))
    vis = run_page(result, opts)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(vis.static_html(), encoding="utf-8")
    return path


def _background(vis) -> None:
    for key in ("top_color", "bottom_color"):
        vis["/Background"].set_property(key, [1.0, 1.0, 1.0])
    vis["/Grid"].set_property("visible", False)
    vis["/Axes"].set_property("visible", False)


def _map(vis, world, opts) -> np.ndarray:
    """Draw the fused map's occupied voxels; returns those below the cut (opaque), (N, 3)."""

    grid = getattr(world, "grid", None)
    if grid is None:
        return np.zeros((0, 3))
    vox = grid.centres(np.argwhere(grid.occupied_mask()))
    bounds = np.asarray(grid.bounds, float).reshape(2, 3)
    framing.draw_floor(vis, bounds)
    if len(vox):
        map_geom.draw_voxels(
            vis, vox, grid.resolution, bounds, "auto", opts.max_cube_faces, opts.cut_height,
            opts.above_cut_opacity,
        )  # fmt: skip
    return vox[vox[:, 2] <= opts.cut_height] if len(vox) else vox


def _routes(vis, robot, result, q) -> None:
    if len(q) < 2:
        return
    route = np.column_stack([q[:, 0], q[:, 1], np.full(len(q), 0.01)])
    vis["wbmp/route/base"].set_object(map_geom.polyline(route, 0x1F5FBF))
    tool = np.array([robot.tool_pose(qk)[:3, 3] for qk in q[:: max(1, len(q) // 300)]])
    vis["wbmp/route/tool"].set_object(map_geom.polyline(tool, 0xC02060))
    ex = np.asarray(result.executed.get("q", np.zeros((0, 9))))
    if len(ex) >= 2:
        true = np.column_stack([ex[:, 0], ex[:, 1], np.full(len(ex), 0.015)])
        vis["wbmp/route/true_base"].set_object(map_geom.polyline(true, 0x707070))


def _motion(result, robot):
    """The commanded motion, or the robot at its start when the first plan failed."""

    tr = result.trajectory
    if tr is not None and len(tr.t):
        return tr

    return SimpleNamespace(t=np.zeros(1), q=start_configuration(result.problem, robot)[None])


def _replan_poses(result) -> list:
    tr = result.trajectory
    return [(float(r.t), tr.q[sample_index(tr, float(r.t)), :2]) for r in result.replans]


def run_page(result, opts: RunPageOptions):
    """The run page of ``result`` as a static ``meshcat.Visualizer`` (see the module docstring)."""
    # lazy: meshcat loads only for views
    from meshcat.animation import Animation

    problem = result.problem
    robot = load_robot(problem.robot_path)
    tr = _motion(result, robot)
    vis = static_visualizer(title=f"wbmp run: {problem.name}")
    _background(vis)
    world = getattr(result, "world", None)
    opaque = _map(vis, world, opts)
    scene = TrueScene(problem.world)
    epochs = run_layers.draw_scene_epochs(vis, scene)
    grid = getattr(world, "grid", None)
    if grid is not None:  # unseen space, as floor cells (they hide nothing)
        res = grid.resolution
        band = run_layers.unseen_columns(
            grid, result.unseen, tr.q[:, :2], opts.unseen_radius, Z_BAND
        )
        run_layers.floor_cells(
            vis, band, res, (0.35, 0.35, 0.5), opts.unseen_opacity, 0.004, "wbmp/unseen/end"
        )
        entered = run_layers.unseen_columns(grid, result.entered_unseen)
        run_layers.floor_cells(
            vis, entered, res, (0.95, 0.75, 0.0), 0.5, 0.007, "wbmp/unseen/entered"
        )
    sonar = run_layers.draw_sonar_returns(vis, result.sonar_returns)
    _routes(vis, robot, result, tr.q)
    if opts.ghost_opacity > 0:
        framing.draw_ghosts(vis, robot, {"start": tr.q[0], "goal": tr.q[-1]}, opts.ghost_opacity)
    hit = run_layers.contact(result, robot, scene)
    if hit is not None:
        run_layers.draw_contact(vis, robot, tr.q[hit[0]], hit[2])

    # framing: the robot at start and end, its route, the target, what changes, the replans
    replans = _replan_poses(result)
    ee = getattr(problem.goal, "end_effector", None)
    target = None if ee is None else np.asarray(ee.position, float)
    route = np.column_stack([tr.q[:, :2], np.zeros(len(tr.q))])
    pts = [framing.interest_points(robot, tr.q, route=route, target=target)]
    pts.append(run_layers.changed_points(scene))
    pts += [np.array([[xy[0], xy[1], 1.8]]) for _, xy in replans]
    pts = np.concatenate([p for p in pts if len(p)])
    direction = framing.view_direction(pts, opaque, tr.q[-1, :2] - tr.q[0, :2])
    run_layers.draw_replans(vis, replans, direction)
    framing.frame_camera(vis, pts, direction)

    rg = RobotGeometry(robot, rgba=opts.robot_rgba)
    rg.draw(vis)
    rg.set_configuration(vis, tr.q[0])
    times, frames = resample(tr.t, tr.q, opts.fps)
    anim = Animation(default_framerate=opts.fps)
    for f, (tf, qf) in enumerate(zip(times, frames, strict=True)):
        with anim.at_frame(vis, f) as frame:
            for name, T in zip(rg.names, rg.placements(qf), strict=True):
                frame[rg.node(name)].set_transform(T)
            now = scene.epoch(float(tf))
            for k, node in enumerate(epochs):
                frame[node].set_property("visible", "boolean", k == now)
            for t0, node in sonar:
                frame[node].set_property("visible", "boolean", bool(tf >= t0))
    vis.set_animation(anim, play=True, repetitions=1)
    return vis
