"""What a solution view looks at: the robot, its route and the target, not the whole map.

* :func:`interest_points` — the robot's collision spheres at the start and at
  the end of the motion, the base route and the target (world, m);
* :func:`view_direction` — the horizontal direction to look from: across the
  route (so it spreads over the picture) and from the side where the fewest
  opaque voxels stand between the camera and the robot;
* :func:`frame_camera` — the smallest camera distance, along that direction
  and from above, at which every interest point is inside meshcat's default
  perspective frustum (75° vertical field of view);
* :func:`draw_floor`, :func:`draw_ghosts` — a floor under the world and the
  start and goal robots drawn translucent.

Pinhole framing: a point at offset ``v`` from the look-at centre, seen from
``s`` along the unit direction ``d``, has depth ``s - v·d`` and lateral offsets
``v·r``, ``v·u``; it is in view when ``|v·r| <= (s - v·d) tan(h_x)`` and
``|v·u| <= (s - v·d) tan(h_y)``, which gives the least ``s`` in closed form.
"""

from __future__ import annotations

import numpy as np

from wbmp.planning.pipeline import start_configuration
from wbmp.viz.robot_geom import RobotGeometry, rgba_to_material

#: meshcat's default camera: three.js PerspectiveCamera(75°, aspect, 0.01, 100)
FOV_Y_DEG = 75.0
#: the narrowest window we frame for (width / height); wider windows show more
ASPECT = 1.33


def interest_points(robot, motion_q=None, q=None, route=None, target=None) -> np.ndarray:
    """(N, 3) world points the camera must show, m.

    Parameters
    ----------
    robot : wbmp.robot.Robot
    motion_q : (M, 9) array, optional
        The motion; its first and last configurations are shown whole.
    q : (9,) array, optional
        Configuration shown when there is no motion.
    route : (K, 3) array, optional
        Base route points.
    target : (3,) array, optional
    """
    pts = []
    configs = [] if motion_q is None else [motion_q[0], motion_q[-1]]
    if not configs and q is not None:
        configs = [np.asarray(q, float)]
    for qk in configs:
        c = np.asarray(robot.sphere_centres(qk), float)
        r = np.asarray(robot.sphere_radii, float)[:, None]
        pts += [c - r, c + r]
    if route is not None and len(route):
        pts.append(np.asarray(route, float).reshape(-1, 3))
    if target is not None:
        pts.append(np.asarray(target, float).reshape(-1)[None, :3])
    return np.concatenate(pts) if pts else np.zeros((1, 3))


def start_of(solution, robot) -> np.ndarray:
    """(9,) start configuration of the problem behind ``solution`` (``home()`` when unknown)."""
    problem = getattr(solution, "problem_spec", None)
    if problem is None:
        return robot.home()

    return start_configuration(problem, robot)


def goal_target(solution):
    """(3,) tool target of the problem behind ``solution``, or None."""
    ee = getattr(
        getattr(getattr(solution, "problem_spec", None), "goal", None), "end_effector", None
    )
    return None if ee is None else np.asarray(ee.position, float)


def _occluders(centre, eye, voxels, radius: float) -> int:
    """Voxels within ``radius`` of the segment eye → centre (both (3,)), excluding its end."""
    if not len(voxels):
        return 0
    seg = centre - eye
    L2 = float(seg @ seg)
    t = np.clip(((voxels - eye) @ seg) / max(L2, 1e-12), 0.0, 1.0)
    near = np.linalg.norm(voxels - (eye + t[:, None] * seg), axis=1) < radius
    return int(np.count_nonzero(near & (t < 0.85)))


def view_direction(
    points, voxels=(), route_dir=None, elevation_deg: float = 40.0, n_azimuths: int = 12
) -> np.ndarray:
    """Unit (3,) direction from the look-at centre towards the camera.

    Each of ``n_azimuths`` horizontal directions is scored by the opaque voxels
    (``voxels`` (V, 3), m) near the sight lines to the centre and the two ends
    of ``points``, plus a penalty for looking along ``route_dir`` ((2,) start →
    goal); the best one is raised by ``elevation_deg``.
    """
    p = np.asarray(points, float).reshape(-1, 3)
    vox = np.asarray(voxels, float).reshape(-1, 3)
    centre = 0.5 * (p.min(axis=0) + p.max(axis=0))
    span = float(np.linalg.norm(p.max(axis=0) - p.min(axis=0))) + 1.0
    el = np.radians(elevation_deg)
    u = None
    if route_dir is not None and np.linalg.norm(route_dir) > 0.3:
        u = np.asarray(route_dir, float) / np.linalg.norm(route_dir)
    if len(vox) > 20000:  # a coarse sample is enough to compare directions
        vox = vox[np.random.default_rng(0).choice(len(vox), 20000, replace=False)]
    looks = [centre, p.min(axis=0), p.max(axis=0)]
    best, best_score = None, np.inf
    for k in range(n_azimuths):
        az = np.radians(-120.0) + 2 * np.pi * k / n_azimuths  # k = 0: front-left, as before
        d = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
        eye = centre + 1.6 * span * d
        score = sum(_occluders(c, eye, vox, 0.25) for c in looks)
        if u is not None:
            score += 0.2 * len(vox) ** 0.5 * abs(float(d[:2] @ u)) / np.cos(el)
        if score < best_score - 1e-9:
            best, best_score = d, score
    return best


def camera_distance(points, centre, direction, fov_y_deg=FOV_Y_DEG, aspect=ASPECT) -> float:
    """Least distance from ``centre`` along ``direction`` that keeps every point in view, m."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    right = np.cross(d, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, d)
    v = np.asarray(points, float).reshape(-1, 3) - centre
    ty = np.tan(np.radians(fov_y_deg) / 2.0)
    tx = aspect * ty
    s = v @ d + np.maximum(np.abs(v @ right) / tx, np.abs(v @ up) / ty)
    return float(max(s.max(), 0.5))


def frame_camera(vis, points, direction, margin: float = 1.12, root: str = "wbmp") -> None:
    """Point meshcat's camera at the centre of ``points`` from ``direction``, all in view.

    meshcat's orbit controls turn around the world origin, so the scene root
    ``root`` is shifted by minus the centre; the camera (in
    ``/Cameras/default/rotated``, y up) gets the offset ``(x, y, z)`` as
    ``(x, z, -y)``.
    """
    p = np.asarray(points, float).reshape(-1, 3)
    centre = 0.5 * (p.min(axis=0) + p.max(axis=0))
    s = margin * camera_distance(p, centre, direction)
    off = s * np.asarray(direction, float) / np.linalg.norm(direction)
    place_camera(vis, centre, off, root)


def place_camera(vis, centre, offset, root: str = "wbmp") -> None:
    """Orbit meshcat's camera around ``centre`` from ``centre + offset``.

    Parameters
    ----------
    centre : array_like, shape (3,)
        Point looked at, world frame (m); the scene root ``root`` is shifted by
        minus it, since meshcat's orbit controls turn around the origin.
    offset : array_like, shape (3,)
        Camera position relative to ``centre``, world frame z up (m); meshcat's
        camera frame is y up, so it is set as ``(x, z, -y)``.
    """
    T = np.eye(4)
    T[:3, 3] = -np.asarray(centre, float)
    vis[root].set_transform(T)
    vis["/Cameras/default"].set_transform(np.eye(4))
    vis["/Cameras/default/rotated/<object>"].set_property(
        "position", [float(offset[0]), float(offset[2]), float(-offset[1])]
    )


def draw_floor(vis, bounds, rgb=(0.90, 0.90, 0.88), path: str = "wbmp/floor") -> None:
    """A 1 cm slab just below z = 0 over the (2, 3) ``bounds`` (m)."""
    # lazy: meshcat loads only for views
    import meshcat.geometry as g

    b = np.asarray(bounds, float).reshape(2, 3)
    size = [float(b[1, 0] - b[0, 0]), float(b[1, 1] - b[0, 1]), 0.01]
    T = np.eye(4)
    T[:3, 3] = [(b[0, 0] + b[1, 0]) / 2, (b[0, 1] + b[1, 1]) / 2, -0.006]
    vis[path].set_object(g.Box(size), rgba_to_material((*rgb, 1.0)))
    vis[path].set_transform(T)


def draw_ghosts(vis, robot, configs: dict, opacity: float = 0.3, rgba=None) -> int:
    """Translucent robots, one per ``{name: q (9,)}``, under ``wbmp/ghosts/<name>``."""

    n = 0
    for name, q in configs.items():
        rg = RobotGeometry(robot, prefix=f"wbmp/ghosts/{name}", opacity=opacity, rgba=rgba)
        n += rg.draw(vis)
        rg.set_configuration(vis, q)
    return n
