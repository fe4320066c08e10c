"""A run as a meshcat animation: the robot follows the commanded motion and obstacles
appear, move and disappear at their event times (docs/design.md §3.2).

Each interval of constant scene (between event times) gets its own group of
obstacle nodes; the animation makes a group visible only during its interval.
"""

from __future__ import annotations

from pathlib import Path

from wbmp.robot import load_robot
from wbmp.run.true_scene import TrueScene
from wbmp.viz.animation import resample
from wbmp.viz.map_geom import draw_primitives
from wbmp.viz.robot_geom import RobotGeometry
from wbmp.viz.static import static_visualizer


def save_run_html(result, path, fps: float = 25.0) -> Path:
    """Write the animation of ``result`` (a :class:`wbmp.run.RunResult`) to ``path``; returns it."""
    # lazy: meshcat loads only for views
    from meshcat.animation import Animation

    problem, tr = result.problem, result.trajectory
    vis = static_visualizer()
    rg = RobotGeometry(load_robot(problem.robot_path))
    rg.draw(vis)
    scene = TrueScene(problem.world)
    groups = []
    for k, t in enumerate(scene.times):
        prefix = f"wbmp/scene/epoch{k}"
        draw_primitives(vis, scene.primitives(t), prefix=prefix)
        groups.append(prefix)
    times, frames = resample(tr.t, tr.q, fps)
    anim = Animation(default_framerate=fps)
    for f, (tf, qf) in enumerate(zip(times, frames, strict=True)):
        with anim.at_frame(vis, f) as frame:
            for name, T in zip(rg.names, rg.placements(qf), strict=True):
                frame[rg.node(name)].set_transform(T)
            now = scene.epoch(float(tf))
            for k, prefix in enumerate(groups):
                frame[prefix].set_property("visible", "boolean", k == now)
    vis.set_animation(anim, play=True, repetitions=1)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(vis.static_html(), encoding="utf-8")
    return path
