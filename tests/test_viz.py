"""meshcat viewer: static HTML content, voxel meshes, screenshots, localhost server, CLI."""

from __future__ import annotations

import base64
import json
import re
import socket
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest
import umsgpack

from wbmp.perception.primitives import Box, Cylinder, Sphere
from wbmp.robot import load_robot
from wbmp.solution import EndEffectorResult, JointPath, Solution, Trajectory
from wbmp.transforms import make_transform
from wbmp.viz import LocalServer, SceneOptions, save_html, scene_html, screenshot_html
from wbmp.viz.animation import resample
from wbmp.viz.map_geom import exposed_faces, voxel_mesh
from wbmp.viz.robot_geom import RobotGeometry
from wbmp.viz.screenshot import find_chromium
from wbmp.viz.static import VIEWER_JS

DATA = Path(__file__).parent / "data"
EXACT = DATA / "perception_problems" / "exact.yaml"


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def make_solution(robot, duration=3.0, dt=0.01) -> Solution:
    q0 = robot.home(base=(0.0, 0.0, 0.0))
    q1 = q0.copy()
    q1[:3] += [1.0, 0.5, 0.6]
    q1[3] += 0.8
    t = np.arange(0.0, duration + 1e-9, dt)
    q = q0 + (q1 - q0) * (t / t[-1])[:, None]
    z = np.zeros(len(t))
    cmd = dict(v=z, omega=z, wheel_left=z, wheel_right=z)
    return Solution(
        problem="viz_test",
        status="solved",
        path=JointPath(s=[0.0, 1.0], q=[q0, q1]),
        trajectory=Trajectory(t=t, q=q, qd=0 * q, qdd=0 * q, base_cmd=cmd),
        end_effector=EndEffectorResult(target=list(robot.tool_pose(q1)[:3, 3])),
    )


def block(lo, n, res=0.05):
    """Centres (n^3, 3) of a solid cube of voxels with min corner ``lo``."""
    i = np.arange(n) + 0.5
    g = np.stack(np.meshgrid(i, i, i, indexing="ij"), -1).reshape(-1, 3)
    return np.asarray(lo, float) + g * res


PRIMS = [
    Box([0.6, 0.4, 0.8], make_transform(p=[1.5, 1.2, 0.4])),
    Cylinder(0.2, 1.5, make_transform(p=[-0.5, 1.2, 0.75])),
    Sphere(0.3, make_transform(p=[1.0, -1.2, 1.0])),
]


def commands(html: str) -> list[dict]:
    """Decoded meshcat commands of a static page written by wbmp.viz."""
    body = html.split("var wbmpScene = [", 1)[1].split("];", 1)[0]
    return [umsgpack.unpackb(base64.b64decode(b)) for b in re.findall(r'"([A-Za-z0-9+/=]+)"', body)]


def test_html_self_contained_with_robot_and_animation(robot, tmp_path):
    sol = make_solution(robot)
    vox = block([2.0, -0.5, 0.0], 6)
    t0 = time.perf_counter()
    path = save_html(sol, None, tmp_path / "scene.html", robot=robot, voxels=vox, primitives=PRIMS)
    elapsed = time.perf_counter() - t0
    html = path.read_text()
    assert elapsed < 5.0
    # offline: no external script, the meshcat bundle inline
    assert not re.search(r"<script[^>]+src=", html)
    assert VIEWER_JS.read_text()[:2000] in html
    cmds = commands(html)
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    rg = RobotGeometry(robot)
    for name in rg.names:
        assert any(p.startswith(f"/meshcat/wbmp/robot/{name}/") for p in objects), name
    assert "/meshcat/wbmp/map/occupied" in objects
    assert sum(p.startswith("/meshcat/wbmp/obstacles/") for p in objects) == 3
    assert {"/meshcat/wbmp/route/base", "/meshcat/wbmp/route/tool"} <= objects
    (anim,) = [c for c in cmds if c["type"] == "set_animation"]
    clips = {a["path"]: a["clip"] for a in anim["animations"]}
    assert set(clips) == {f"/meshcat/wbmp/robot/{n}" for n in rg.names}
    # 3 s at 25 fps: 76 frames; the last frame puts the parts where FK puts them at q[-1]
    clip = clips["/meshcat/wbmp/robot/ulm_tool_capsule"]
    pos = next(tr for tr in clip["tracks"] if tr["name"] == ".position")
    assert len(pos["keys"]) == 76
    assert clip["fps"] == pytest.approx(25.0)
    names = rg.names
    T_end = rg.placements(sol.trajectory.q[-1])[names.index("ulm_tool_capsule")]
    np.testing.assert_allclose(pos["keys"][-1]["value"], T_end[:3, 3], atol=1e-6)
    T_start = rg.placements(sol.trajectory.q[0])[names.index("ulm_tool_capsule")]
    np.testing.assert_allclose(pos["keys"][0]["value"], T_start[:3, 3], atol=1e-6)


def test_capsule_axis_matches_coal(robot):
    """meshcat cylinders are along y: the drawn capsule axis must be coal's z axis."""
    rg = RobotGeometry(robot)
    from wbmp.viz.robot_geom import shape_parts

    obj = next(o for o in rg.geom_model.geometryObjects if o.name == "ulm_link2_capsule")
    parts = {name: T for name, _, T in shape_parts(obj.geometry)}
    np.testing.assert_allclose(parts["cyl"][:3, :3] @ [0, 1, 0], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(parts["top"][:3, 3], [0, 0, obj.geometry.halfLength])


def test_resample_frames():
    t = np.linspace(0, 2.0, 201)
    q = np.column_stack([t, 2 * t])
    times, frames = resample(t, q, fps=25)
    assert len(times) == 51
    np.testing.assert_allclose(frames[:, 1], 2 * times)
    times, _ = resample(t, q, fps=25, max_frames=10)
    assert len(times) == 10


def test_voxel_faces_only_on_the_surface():
    res = 0.05
    assert exposed_faces(block([0, 0, 0], 1, res), res).sum() == 6
    solid = block([0, 0, 0], 3, res)
    assert exposed_faces(solid, res).sum() == 54  # 6 sides x 9 faces
    mesh = voxel_mesh(solid, res)
    assert mesh.geometry.vertices.shape == (54 * 4, 3)
    assert mesh.geometry.faces.shape == (54 * 2, 3)
    # the mesh spans the block's outer boundary exactly
    np.testing.assert_allclose(mesh.geometry.vertices.min(axis=0), [0, 0, 0], atol=1e-6)
    np.testing.assert_allclose(mesh.geometry.vertices.max(axis=0), [0.15] * 3, atol=1e-6)


@pytest.mark.parametrize("n_voxels", [10_000, 50_000])
def test_map_html_size_for_large_maps(n_voxels):
    rng = np.random.default_rng(0)
    idx = rng.choice(160 * 120 * 40, n_voxels, replace=False)
    vox = (np.stack(np.unravel_index(idx, (160, 120, 40)), -1) + 0.5) * 0.05
    t0 = time.perf_counter()
    html = scene_html(voxels=vox, resolution=0.05)
    assert time.perf_counter() - t0 < 5.0
    assert len(html) < 15e6
    assert "/meshcat/wbmp/robot" not in {c["path"] for c in commands(html)}


def test_map_only_view_of_a_built_world(robot):
    from wbmp.perception import build_world
    from wbmp.problem import load_problem

    world = build_world(load_problem(EXACT), robot)
    html = scene_html(world)
    cmds = commands(html)
    paths = {c["path"] for c in cmds if c["type"] == "set_object"}
    assert "/meshcat/wbmp/map/occupied" in paths
    assert not any(p.startswith("/meshcat/wbmp/robot") for p in paths)
    occ = next(c for c in cmds if c["path"] == "/meshcat/wbmp/map/occupied")
    assert occ["object"]["object"]["type"] in ("Mesh", "Points")


def test_options_validated():
    from wbmp.errors import InputError

    with pytest.raises(InputError):
        SceneOptions(voxel_style="voxels")
    with pytest.raises(InputError):
        SceneOptions(primitive_opacity=0.0)


@pytest.mark.skipif(find_chromium() is None, reason="chromium is not installed")
def test_screenshot_draws_the_scene(robot, tmp_path):
    from PIL import Image

    html = tmp_path / "shot.html"
    html.write_text(
        scene_html(
            robot=robot,
            q=robot.home(base=(0.0, 0.0, 0.3)),
            voxels=block([1.2, -0.4, 0.0], 4, 0.1),
            resolution=0.1,
            primitives=PRIMS[:1],
        )
    )
    t0 = time.perf_counter()
    png = screenshot_html(html, tmp_path / "shot.png", size=(640, 400), budget_ms=5000)
    assert time.perf_counter() - t0 < 30.0
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    assert img.shape == (400, 640, 3)
    bg = np.array([255, 255, 255])  # SceneOptions.background, white
    drawn = np.abs(img - bg).sum(axis=-1) > 30
    drawn[:30, 440:] = False  # meshcat's "Open Controls" bar, top right
    assert drawn.mean() > 0.01
    colours = {tuple(c) for c in (img[drawn] // 32)}
    assert len(colours) >= 8  # robot orange/grey, voxel height colours, translucent box


def _listening(port: int) -> list[str]:
    """Local addresses (hex as in /proc/net/tcp*) in LISTEN state on ``port``."""
    out = []
    for f in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(f).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            cols = line.split()
            addr, p = cols[1].split(":")
            if int(p, 16) == port and cols[3] == "0A":
                out.append(addr)
    return out


def _non_loopback_ip() -> str | None:
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.connect(("10.254.254.254", 1))
            ip = s.getsockname()[0]
    except OSError:
        return None
    return None if ip.startswith("127.") else ip


def test_live_server_binds_localhost_only(robot):
    server = LocalServer()
    try:
        assert server.url.startswith("http://127.0.0.1:")
        listening = _listening(server.port)
        assert listening == ["0100007F"]  # 127.0.0.1 only, no 0.0.0.0 and no [::]
        with urllib.request.urlopen(server.url, timeout=5) as resp:
            assert resp.status == 200
            assert b"meshcat" in resp.read().lower()
        ip = _non_loopback_ip()
        if ip is not None:
            with pytest.raises(OSError):
                socket.create_connection((ip, server.port), timeout=2).close()
        from wbmp.viz import build_scene

        build_scene(server.vis, None, None, robot, voxels=block([1, 0, 0], 2))
        assert "MeshCat.Viewer" in server.vis.static_html()
    finally:
        server.close()
    assert server.proc.poll() is not None
    assert _listening(server.port) == []


def test_view_command_writes_html(robot, tmp_path):
    from wbmp.cli import main

    sol = make_solution(robot)
    d = sol.to_dict()
    d["problem_file"] = str(EXACT)
    sol_path = tmp_path / "solution.json"
    sol_path.write_text(json.dumps(d))
    out = tmp_path / "view.html"
    assert main(["view", str(sol_path), "--html", str(out)]) == 0
    paths = {c["path"] for c in commands(out.read_text()) if c["type"] == "set_object"}
    assert "/meshcat/wbmp/map/occupied" in paths and "/meshcat/wbmp/target/triad" in paths
    # without a problem: the motion only
    sol.save(tmp_path / "bare.json")
    assert main(["view", str(tmp_path / "bare.json"), "--html", str(out)]) == 0
    paths = {c["path"] for c in commands(out.read_text()) if c["type"] == "set_object"}
    assert "/meshcat/wbmp/map/occupied" not in paths
    (tmp_path / "bad.json").write_text("{not json")
    assert main(["view", str(tmp_path / "bad.json"), "--html", str(out)]) == 2


def test_serve_non_blocking_builds_the_scene_and_closes(robot):
    from wbmp.viz import serve

    server = serve(make_solution(robot), None, robot, block=False)
    try:
        html = server.vis.static_html()
        assert "MeshCat.Viewer" in html and server.url.startswith("http://127.0.0.1:")
    finally:
        server.close()
    assert server.proc.poll() is not None
