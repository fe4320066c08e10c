"""The timed trajectory as a meshcat animation (one transform track per robot part)."""

from __future__ import annotations

import numpy as np
from meshcat.animation import Animation


def resample(t, q, fps: float = 25.0, max_frames: int = 2000) -> tuple[np.ndarray, np.ndarray]:
    """Linearly resample a trajectory at ``fps`` frames per second.

    Parameters
    ----------
    t : (M,) array
        Sample times, s, increasing.
    q : (M, n) array
        Configurations.
    fps : float
        Frame rate of the animation, 1/s.
    max_frames : int
        Upper bound on the frame count (the rate drops for long motions).

    Returns
    -------
    times : (F,) array
        Frame times, s, from ``t[0]`` to ``t[-1]`` (both included).
    q_frames : (F, n) array
    """
    t = np.asarray(t, float).reshape(-1)
    q = np.asarray(q, float).reshape(len(t), -1)
    if len(t) < 2 or t[-1] <= t[0]:
        return t[:1].copy(), q[:1].copy()
    n = int(np.ceil((t[-1] - t[0]) * fps)) + 1
    n = max(2, min(n, int(max_frames)))
    times = np.linspace(t[0], t[-1], n)
    frames = np.column_stack([np.interp(times, t, q[:, j]) for j in range(q.shape[1])])
    return times, frames


def robot_animation(vis, robot_geom, t, q, fps: float = 25.0, max_frames: int = 2000):
    """Build the animation of ``robot_geom`` following ``(t, q)``.

    Parameters
    ----------
    vis : meshcat.Visualizer
        Root visualizer (paths of the tracks are taken relative to it).
    robot_geom : wbmp.viz.robot_geom.RobotGeometry
    t : (M,) array, s
    q : (M, 9) array
    fps : float
        Target frame rate (frames are at exact times ``t0 + k * duration / (F - 1)``).

    Returns
    -------
    animation : meshcat.animation.Animation
    info : dict
        ``frames`` (F), ``fps`` (effective frame rate, 1/s), ``duration`` (s).
    """
    times, frames = resample(t, q, fps, max_frames)
    duration = float(times[-1] - times[0]) if len(times) > 1 else 0.0
    eff_fps = (len(times) - 1) / duration if duration > 0 else float(fps)
    # meshcat keys are frame numbers played at the clip's fps; a fractional fps is fine
    anim = Animation(default_framerate=eff_fps)
    for k, qk in enumerate(frames):
        with anim.at_frame(vis, k) as frame:
            for name, T in zip(robot_geom.names, robot_geom.placements(qk), strict=True):
                frame[robot_geom.node(name)].set_transform(T)
    return anim, {"frames": len(times), "fps": eff_fps, "duration": duration}
