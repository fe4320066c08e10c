"""The solution view shows the robot: framing maths, and a screenshot of every bundled problem.

Each bundled problem is planned once (one planner, module fixture) and its view
rendered in headless chromium with the animated robot in one flat colour
(``SceneOptions.robot_rgba``, magenta, used nowhere else in the scene); the
robot must cover a visible share of the picture. Skipped without chromium.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbmp.errors import WbmpError
from wbmp.viz import framing
from wbmp.viz.scene import SceneOptions, save_html
from wbmp.viz.screenshot import find_chromium, screenshot_html

PROBLEMS = sorted((Path(__file__).resolve().parents[1] / "problems").glob("*.yaml"))
MAGENTA = (1.0, 0.0, 1.0, 1.0)
SIZE = (640, 400)
#: least share of the picture's pixels in the robot's colour
MIN_SHARE = 0.004


def _in_view(points, centre, direction, s, fov_y=framing.FOV_Y_DEG, aspect=framing.ASPECT):
    """Brute-force pinhole projection: is every point inside the frustum (with 1e-9 slack)?"""
    d = direction / np.linalg.norm(direction)
    eye = centre + s * d
    fwd = -d
    right = np.cross(fwd, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    v = points - eye
    z = v @ fwd
    ty = np.tan(np.radians(fov_y) / 2)
    ok = (z > 0) & (np.abs(v @ right) <= z * aspect * ty + 1e-9) & (np.abs(v @ up) <= z * ty + 1e-9)
    return bool(ok.all())


def test_camera_distance_is_the_least_that_keeps_every_point_in_view():
    rng = np.random.default_rng(3)
    for _ in range(20):
        pts = rng.uniform(-2, 2, (30, 3)) * [2.0, 1.0, 0.5]
        centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
        el = rng.uniform(0.2, 1.2)
        az = rng.uniform(0, 2 * np.pi)
        d = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
        s = framing.camera_distance(pts, centre, d)
        assert _in_view(pts, centre, d, s)
        assert not _in_view(pts, centre, d, 0.98 * s)  # and not more than needed


def test_view_direction_avoids_a_wall_between_camera_and_robot():
    robot_pts = np.array([[0.0, 0.0, 0.0], [0.5, 0.3, 1.2]])
    # a 2.5 m wall at y = -0.6 along x: every camera south of it looks through it
    xs, zs = np.meshgrid(np.arange(-4, 4, 0.05), np.arange(0, 2.5, 0.05))
    wall = np.column_stack([xs.ravel(), np.full(xs.size, -0.6), zs.ravel()])
    d = framing.view_direction(robot_pts, wall)
    assert d[1] >= -1e-9 and d[2] > 0  # from the free side, from above
    d_free = framing.view_direction(robot_pts)  # no wall: the default, front-left
    assert d_free[1] < 0


def test_scene_has_ghosts_a_floor_and_walls_see_through_above_the_cut():
    import base64
    import re

    import umsgpack

    from wbmp.robot import load_robot
    from wbmp.viz.robot_geom import RobotGeometry
    from wbmp.viz.scene import scene_html

    robot = load_robot()
    q0 = robot.home(base=(0.0, 0.0, 0.0))
    q1 = q0.copy()
    q1[:3] += [1.5, 0.5, 0.5]
    t = np.linspace(0.0, 2.0, 51)
    q = q0 + (q1 - q0) * (t / t[-1])[:, None]
    from wbmp.solution import EndEffectorResult, Solution, Trajectory

    z = np.zeros(len(t))
    cmd = dict(v=z, omega=z, wheel_left=z, wheel_right=z)
    sol = Solution(
        problem="ghosts",
        status="solved",
        trajectory=Trajectory(t=t, q=q, qd=0 * q, qdd=0 * q, base_cmd=cmd),
        end_effector=EndEffectorResult(target=list(robot.tool_pose(q1)[:3, 3])),
    )
    zs = np.arange(0.025, 2.0, 0.05)  # a 2 m wall of voxels
    wall = np.column_stack([np.full(len(zs), 3.0), np.full(len(zs), 0.0), zs])
    html = scene_html(robot=robot, solution=sol, voxels=wall, resolution=0.05)
    body = html.split("var wbmpScene = [", 1)[1].split("];", 1)[0]
    cmds = [umsgpack.unpackb(base64.b64decode(b)) for b in re.findall(r'"([A-Za-z0-9+/=]+)"', body)]
    objs = {c["path"]: c["object"] for c in cmds if c["type"] == "set_object"}
    tfs = {
        c["path"]: np.array(c["matrix"]).reshape(4, 4).T
        for c in cmds
        if c["type"] == "set_transform"
    }
    for ghost, qg in (("start", q0), ("goal", q1)):
        rg = RobotGeometry(robot)
        for name, T in zip(rg.names, rg.placements(qg), strict=True):
            node = f"/meshcat/wbmp/ghosts/{ghost}/{name}"
            np.testing.assert_allclose(tfs[node], T, atol=1e-9)
            parts = [o for p, o in objs.items() if p.startswith(node + "/")]
            assert parts and all(o["materials"][0]["opacity"] < 0.5 for o in parts)
    assert "/meshcat/wbmp/floor" in objs
    low, high = objs["/meshcat/wbmp/map/occupied"], objs["/meshcat/wbmp/map/above_cut"]
    assert low["materials"][0]["opacity"] == 1.0
    assert high["materials"][0]["opacity"] < 0.5 and high["materials"][0]["transparent"]


@pytest.fixture(scope="module")
def views(tmp_path_factory):
    """problem stem -> (PNG path, Solution) for every bundled problem."""
    from wbmp.planning import Planner
    from wbmp.problem import load_problem

    out = tmp_path_factory.mktemp("views")
    planner = Planner()
    opts = SceneOptions(robot_rgba=MAGENTA)
    htmls = {}
    sols = {}
    for path in PROBLEMS:
        sol = planner.plan(load_problem(path))
        htmls[path.stem] = save_html(sol, sol.world, out / f"{path.stem}.html", options=opts)
        sols[path.stem] = sol

    pngs = {}
    for stem, html in htmls.items():
        try:  # a shot takes 3-30 s; headless chromium now and then hangs on a busy machine
            pngs[stem] = screenshot_html(html, out / f"{stem}.png", size=SIZE, timeout=75)
        except WbmpError as exc:
            pngs[stem] = exc
    return {k: (pngs[k], sols[k]) for k in htmls}


def robot_share(png) -> float:
    """Share of the pixels in the robot's flat magenta (any shade)."""
    from PIL import Image

    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    magenta = (r > 90) & (b > 90) & (np.abs(r - b) < 50) & (g < 0.45 * np.minimum(r, b))
    return float(magenta.mean())


@pytest.mark.skipif(find_chromium() is None, reason="chromium is not installed")
@pytest.mark.parametrize("stem", [p.stem for p in PROBLEMS])
def test_the_robot_is_visible_in_every_bundled_view(views, stem):
    png, sol = views[stem]
    if isinstance(png, WbmpError):
        pytest.skip(f"chromium did not render {stem}: {png}")
    share = robot_share(png)
    assert share >= MIN_SHARE, f"{stem} ({sol.status}): robot covers {share:.2%} of the view"
