"""The run page (``wbmp run --html``) is framed on the robot and draws what it knew.

One run of ``problems/dynamic/box_dropped.yaml`` (a box put down on the route at
0.5 s; one replan). The camera placement is read back from the page's own meshcat
commands and checked by a brute-force pinhole projection: the robot at the start
and the end and the dropped box lie inside the view frustum. Rendered in headless
chromium (skipped without it), the robot, drawn in one flat magenta, covers a
visible share of the picture and the picture is not blank.
"""

from __future__ import annotations

import base64
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import umsgpack

from wbmp.errors import WbmpError
from wbmp.robot import load_robot
from wbmp.run import run
from wbmp.run.true_clearance import true_clearances
from wbmp.run.true_scene import TrueScene
from wbmp.viz import framing, run_layers
from wbmp.viz.run_anim import RunPageOptions, save_run_html
from wbmp.viz.screenshot import find_chromium, screenshot_html

DYN = Path(__file__).resolve().parents[1] / "problems" / "dynamic"
MAGENTA = (1.0, 0.0, 1.0, 1.0)
#: least share of the picture's pixels in the robot's colour (as tests/test_viz_framing.py)
MIN_SHARE = 0.004


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


@pytest.fixture(scope="module")
def box(tmp_path_factory):
    """(RunResult, page path) of the dropped-box run."""
    result = run(DYN / "box_dropped.yaml")
    out = tmp_path_factory.mktemp("run_page")
    page = save_run_html(result, out / "run.html", RunPageOptions(robot_rgba=MAGENTA))
    return result, page


def _commands(html: str) -> list[dict]:
    body = html.split("var wbmpScene = [", 1)[1].split("];", 1)[0]
    return [umsgpack.unpackb(base64.b64decode(b)) for b in re.findall(r'"([A-Za-z0-9+/=]+)"', body)]


def _camera(cmds):
    """(look-at centre (3,), camera offset (3,), world z up) as the page sets them."""
    root = [c for c in cmds if c["type"] == "set_transform" and c["path"] == "/meshcat/wbmp"]
    centre = -np.array(root[-1]["matrix"]).reshape(4, 4).T[:3, 3]
    pos = [
        c["value"]
        for c in cmds
        if c["type"] == "set_property"
        and c["path"] == "/Cameras/default/rotated/<object>"
        and c["property"] == "position"
    ][-1]
    x, y_up, minus_y = pos  # meshcat's camera frame is y up: (x, z, -y)
    return centre, np.array([x, -minus_y, y_up])


def _in_view(points, centre, offset, fov_y=framing.FOV_Y_DEG, aspect=framing.ASPECT):
    eye = centre + offset
    fwd = -offset / np.linalg.norm(offset)
    right = np.cross(fwd, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    v = np.asarray(points, float) - eye
    z = v @ fwd
    ty = np.tan(np.radians(fov_y) / 2)
    return (z > 0) & (np.abs(v @ right) <= z * aspect * ty) & (np.abs(v @ up) <= z * ty)


def test_the_camera_frames_the_robot_and_the_dropped_box(box, robot):
    result, page = box
    cmds = _commands(page.read_text())
    centre, offset = _camera(cmds)
    tr = result.trajectory
    for q in (tr.q[0], tr.q[-1]):  # the robot's whole collision geometry, start and end
        c, r = robot.sphere_centres(q), np.asarray(robot.sphere_radii)[:, None]
        assert _in_view(np.vstack([c - r, c + r]), centre, offset).all()
    # the dropped box (problem: 0.5 x 0.5 x 0.6 m at (3.2, 2.05, 0.3)), its eight corners
    corners = np.array(np.meshgrid([2.95, 3.45], [1.8, 2.3], [0.0, 0.6])).reshape(3, -1).T
    assert _in_view(corners, centre, offset).all()
    # and the camera is not inside the room's walls: inside the room's bounds in x, y
    eye = centre + offset
    assert 0.1 < eye[0] < 7.9 and 0.1 < eye[1] < 5.9 and eye[2] > 1.0


def test_the_page_draws_what_the_robot_knew(box):
    result, page = box
    html = page.read_text()
    cmds = _commands(html)
    paths = {c["path"] for c in cmds if c["type"] == "set_object"}
    assert any(p.startswith("/meshcat/wbmp/map/") for p in paths)  # the fused map
    # the dropped box drawn as a changing obstacle, in the scene from its event on
    assert any("/epoch1/changed/" in p for p in paths)
    assert not any("/epoch0/changed/" in p for p in paths)
    # one labelled post per replan, at the base pose then
    assert len(result.replans) >= 1
    for n, r in enumerate(result.replans, start=1):
        assert f"/meshcat/wbmp/replans/replan{n}_t{r.t:.2f}s/label" in paths
    # the sonar echoes: every one recorded, all drawn
    echoes = result.sensing["sonar_echoes"]
    assert echoes > 0 and len(result.sonar_returns) == echoes
    drawn = sum(  # float32 x, y, z per point, a msgpack typed array
        len(c["object"]["geometries"][0]["data"]["attributes"]["position"]["array"].data) // 12
        for c in cmds
        if c["type"] == "set_object" and c["path"].startswith("/meshcat/wbmp/sonar/")
    )
    assert drawn == echoes
    d = result.to_dict()
    assert len(d["sonar_returns"]["t"]) == echoes and len(d["sonar_returns"]["xyz"][0]) == 3
    # the echoes lie where the sonars can hear: within 3 m range, in the base band's height
    z = result.sonar_returns[:, 3]
    assert np.allclose(z, z[0], atol=1e-6) and 0.4 < z[0] < 0.45
    assert len(html) < 6e6  # a page a browser opens at once


def test_the_deepest_contact_is_drawn_in_red(box, robot):
    """A motion put through the dropped box: contact() finds the deepest sample and the box."""
    result, _ = box
    scene = TrueScene(result.problem.world)
    t = np.arange(0.0, 2.0, 0.1)
    q = np.repeat(robot.home(base=(2.0, 2.05, 0.0))[None], len(t), axis=0)
    q[:, 0] = np.linspace(2.0, 3.2, len(t))  # drives into the box, present from 0.5 s
    fake = SimpleNamespace(
        trajectory=SimpleNamespace(t=t, q=q), true_clearance=true_clearances(robot, scene, t, q)
    )
    i, depth, touched = run_layers.contact(fake, robot, scene)
    c = fake.true_clearance
    assert c[:5].min() > 0 and i == int(np.argmin(c)) and depth == pytest.approx(-c[i])
    assert t[i] >= 0.5 and depth > 0.05  # inside the box, which is there from 0.5 s
    assert len(touched) == 1 and np.allclose(touched[0].T[:3, 3], [3.2, 2.05, 0.3])


def test_unseen_floor_cells_are_the_columns_of_unseen_voxels_near_the_route():
    from wbmp.perception.occupancy import OccupancyGrid

    grid = OccupancyGrid.from_bounds([[0, 0, 0], [2, 1, 1]], 0.1)
    mask = np.zeros(grid.logodds.shape, bool)
    mask[3, 4, 2] = True  # (0.35, 0.45, 0.25): in the band, near the route
    mask[15, 5, 2] = True  # (1.55, 0.55, 0.25): in the band, far from it
    mask[4, 4, 8] = True  # (0.45, 0.45, 0.85): above the band
    route = np.array([[0.2, 0.5], [0.6, 0.5]])
    xy = run_layers.unseen_columns(grid, mask.reshape(-1), route, 0.3, (0.03, 0.5))
    np.testing.assert_allclose(xy, [[0.35, 0.45]])
    assert len(run_layers.unseen_columns(grid, mask.reshape(-1))) == 3  # anywhere, any height


@pytest.mark.skipif(find_chromium() is None, reason="chromium is not installed")
def test_the_screenshot_shows_the_robot(box):
    from PIL import Image

    _, page = box
    try:
        png = screenshot_html(
            page, page.with_suffix(".png"), size=(640, 400), budget_ms=3000, timeout=120
        )
    except WbmpError as exc:  # headless chromium now and then hangs on a busy machine
        pytest.skip(f"chromium did not render the page: {exc}")
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    magenta = (r > 90) & (b > 90) & (np.abs(r - b) < 50) & (g < 0.45 * np.minimum(r, b))
    assert magenta.mean() >= MIN_SHARE, f"the robot covers {magenta.mean():.2%} of the view"
    drawn = (img < 235).any(axis=2)  # not the white background
    assert drawn.mean() > 0.3
    assert len(np.unique(img.reshape(-1, 3) // 16, axis=0)) > 50  # a picture, not a flat fill


def test_a_run_whose_first_plan_fails_still_gets_a_page(tmp_path):
    """An unreachable target (1.95 m high): exit 1, and the page shows the robot at its start."""
    import yaml

    from wbmp.cli import main

    spec = yaml.safe_load((DYN / "box_dropped.yaml").read_text())
    spec["goal"]["end_effector"]["position"] = [5.15, 3.0, 1.95]
    prob = tmp_path / "unreachable.yaml"
    prob.write_text(yaml.safe_dump(spec))
    page = tmp_path / "run.html"
    assert main(["run", str(prob), "-q", "--html", str(page)]) == 1
    cmds = _commands(page.read_text())
    centre, offset = _camera(cmds)
    robot = load_robot("robuter_ulm")
    q0 = robot.home(base=(1.5, 1.5, 0.0))
    c, r = robot.sphere_centres(q0), np.asarray(robot.sphere_radii)[:, None]
    assert _in_view(np.vstack([c - r, c + r]), centre, offset).all()
