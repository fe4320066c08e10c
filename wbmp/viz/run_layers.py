"""What the robot knew during a run, as meshcat layers of the run page.

* :func:`changed_keys` — which obstacles the scene events add, remove or move;
* :func:`unseen_columns` and :func:`floor_cells` — the floor cells under space no sensor
  had observed (in the base's height band, near the route) or that the body entered unseen;
* :func:`draw_sonar_returns` — the echoes, one point group per time slice (shown from
  its time on by the animation);
* :func:`draw_replans` — a post at the base pose of every replan, with its time;
* :func:`contact` and :func:`draw_contact` — the deepest contact with the true scene:
  the robot there and the obstacles it enters, in red.

Every layer sits under its own node of ``wbmp/`` (``map``, ``unseen``, ``sonar``,
``replans``, ``contact``), which the viewer's control panel can hide.
"""

from __future__ import annotations

import io

import meshcat.geometry as g
import numpy as np

from wbmp.perception.primitives import primitive_from_spec
from wbmp.planning.verify.coal_check import MotionVerifier
from wbmp.run.true_clearance import CONTACT_TOL
from wbmp.viz.map_geom import draw_primitives
from wbmp.viz.robot_geom import RobotGeometry, rgba_to_material

#: the true scene's obstacles (translucent orange, as in ``wbmp solve --html``)
SCENE_RGBA = (0.9, 0.45, 0.1, 0.3)
#: obstacles the scene events add, remove or move
CHANGED_RGBA = (0.6, 0.15, 0.85, 0.6)
#: the deepest contact: the robot there and what it enters
CONTACT_RGBA = (0.95, 0.05, 0.05, 0.7)
REPLAN_RGB = (0.95, 0.65, 0.0)


def changed_keys(scene) -> set:
    """Keys (text) of the obstacle specs not present, unchanged, at every event time."""
    per = [{_key(s) for s in scene.specs(t)} for t in scene.times]
    return set.union(*per) - set.intersection(*per) if per else set()


def _key(spec) -> str:
    return repr(sorted(spec.to_dict().items()))


def draw_scene_epochs(vis, scene, prefix: str = "wbmp/scene") -> list[str]:
    """Each interval of constant scene as a node ``prefix/epoch<k>``; returns the nodes.

    Obstacles that change over the run are drawn in :data:`CHANGED_RGBA`.
    """

    changed = changed_keys(scene)
    nodes = []
    for k, t in enumerate(scene.times):
        node = f"{prefix}/epoch{k}"
        specs = scene.specs(t)
        same = [primitive_from_spec(s) for s in specs if _key(s) not in changed]
        new = [primitive_from_spec(s) for s in specs if _key(s) in changed]
        draw_primitives(vis, same, prefix=f"{node}/static", rgba=SCENE_RGBA)
        draw_primitives(vis, new, prefix=f"{node}/changed", rgba=CHANGED_RGBA)
        nodes.append(node)
    return nodes


def changed_points(scene) -> np.ndarray:
    """(N, 3) corners of the bounding boxes of every changed obstacle, at every time, m."""

    changed = changed_keys(scene)
    pts = []
    for t in scene.times:
        for s in scene.specs(t):
            if _key(s) in changed:
                pts.append(_corners(primitive_from_spec(s)))
    return np.concatenate(pts) if pts else np.zeros((0, 3))


def _corners(prim) -> np.ndarray:
    T = np.asarray(prim.T, float)
    if getattr(prim, "size", None) is not None:
        h = 0.5 * np.asarray(prim.size, float)
    elif getattr(prim, "height", None) is not None:
        h = np.array([prim.radius, prim.radius, 0.5 * prim.height], float)
    else:
        h = np.full(3, float(prim.radius))
    signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
    return (T[:3, :3] @ (signs * h).T).T + T[:3, 3]


def unseen_columns(grid, mask, route_xy=None, radius: float = 0.8, z_band=None) -> np.ndarray:
    """(N, 2) centres of the map's columns holding a voxel of ``mask`` (flat bool over
    ``grid``) with its centre in ``z_band`` (lo, hi) m (None: any height), within
    ``radius`` m of the base route ``route_xy`` (K, 2) (None: anywhere)."""
    shape = grid.logodds.shape
    m = np.asarray(mask, bool).reshape(-1)
    if m.size != int(np.prod(shape)) or not m.any():
        return np.zeros((0, 2))
    m = m.reshape(shape)
    if z_band is not None:
        zc = grid.axis_centres(2)
        m = m[:, :, (zc >= z_band[0]) & (zc <= z_band[1])]
    cols = m.any(axis=2)
    xs, ys = grid.axis_centres(0), grid.axis_centres(1)
    if route_xy is not None:
        near = np.zeros(shape[:2], bool)
        r = np.asarray(route_xy, float).reshape(-1, 2)
        for p in r[:: max(1, len(r) // 400)]:
            near |= (xs[:, None] - p[0]) ** 2 + (ys[None, :] - p[1]) ** 2 <= radius**2
        cols &= near
    ij = np.argwhere(cols)
    return np.column_stack([xs[ij[:, 0]], ys[ij[:, 1]]])


def floor_cells(vis, xy, resolution, rgb, opacity, z: float, path: str) -> int:
    """Flat translucent squares (edge ``resolution`` m) at height ``z`` over ``xy`` (N, 2)."""
    c = np.asarray(xy, float).reshape(-1, 2)
    if not len(c):
        return 0
    h = 0.5 * float(resolution)
    corners = np.array([[-h, -h], [h, -h], [h, h], [-h, h]])
    v = (c[:, None, :] + corners[None]).reshape(-1, 2)
    verts = np.column_stack([v, np.full(len(v), float(z))]).astype(np.float32)
    base = 4 * np.arange(len(c))[:, None]
    faces = (base + np.array([[0, 1, 2, 0, 2, 3]])).reshape(-1, 3).astype(np.uint32)
    material = g.MeshBasicMaterial(
        color=_hex(rgb), opacity=float(opacity), transparent=True, depthWrite=False
    )
    vis[path].set_object(g.Mesh(g.TriangularMeshGeometry(verts, faces), material))
    return len(c)


def _hex(rgb) -> int:
    r, gr, b = (int(round(255 * float(x))) for x in rgb)
    return (r << 16) | (gr << 8) | b


def draw_sonar_returns(vis, returns, slice_s: float = 0.5, path: str = "wbmp/sonar"):
    """Echo points (E, 4) [t, x, y, z] in groups of ``slice_s`` s; returns [(t0, node)].

    Colours go from light (early) to dark (late) teal.
    """
    e = np.asarray(returns, float).reshape(-1, 4)
    if not len(e):
        return []
    t_end = max(float(e[:, 0].max()), 1e-9)
    out = []
    for k in range(int(np.floor(t_end / slice_s)) + 1):
        sel = (e[:, 0] >= k * slice_s) & (e[:, 0] < (k + 1) * slice_s)
        if not sel.any():
            continue
        f = k * slice_s / t_end
        rgb = np.array([0.45, 0.85, 0.8]) * (1 - f) + np.array([0.0, 0.35, 0.3]) * f
        col = np.tile(rgb, (int(sel.sum()), 1)).astype(np.float32)
        node = f"{path}/t{k * slice_s:06.2f}"
        obj = g.PointCloud(e[sel, 1:].T.astype(np.float32), col.T, size=0.035)
        vis[node].set_object(obj)
        out.append((k * slice_s, node))
    return out


def text_texture(text: str, px: int = 40) -> tuple[bytes, float]:
    """(PNG bytes of ``text`` dark on a light label, width / height)."""
    # lazy: Pillow loads only for images
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default(size=px)
    x0, y0, x1, y1 = ImageDraw.Draw(Image.new("RGB", (1, 1))).textbbox((0, 0), text, font=font)
    w, h = x1 - x0 + px // 2, y1 - y0 + px // 2
    img = Image.new("RGBA", (w, h), (255, 248, 225, 230))
    ImageDraw.Draw(img).text((px // 4 - x0, px // 4 - y0), text, fill=(60, 40, 0, 255), font=font)
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue(), w / h


def facing(direction) -> np.ndarray:
    """Rotation (3, 3): x the screen's right, y its up, z ``direction`` (to the camera)."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    right = np.cross(-d, [0.0, 0.0, 1.0])
    right /= max(np.linalg.norm(right), 1e-12)
    up = np.cross(right, -d)
    return np.column_stack([right, up, d])


def draw_replans(vis, records, view_dir, height: float = 1.7, path: str = "wbmp/replans"):
    """A post at each base pose ``(t, (x, y))`` in ``records`` and a label with its time.

    Labels face the camera direction ``view_dir`` (3,); returns the post tops (N, 3).
    """
    post = rgba_to_material((*REPLAN_RGB, 1.0))
    R = facing(view_dir)
    tops = []
    for n, (t, xy) in enumerate(records, start=1):
        node = vis[f"{path}/replan{n}_t{t:.2f}s"]
        T = np.eye(4)
        T[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # meshcat cylinders stand on y
        T[:3, 3] = [xy[0], xy[1], height / 2]
        node["post"].set_object(g.Cylinder(height, 0.02), post)
        node["post"].set_transform(T)
        png, aspect = text_texture(f"replan {n}: t = {t:.2f} s")
        tex = g.MeshBasicMaterial(
            map=g.ImageTexture(image=g.PngImage(png)), transparent=True, opacity=0.95
        )
        L = np.eye(4)
        L[:3, :3] = R
        top = np.array([xy[0], xy[1], height + 0.12])
        L[:3, 3] = top
        node["label"].set_object(g.Box([0.16 * aspect, 0.16, 0.002]), tex)
        node["label"].set_transform(L)
        tops.append(top)
    return np.array(tops).reshape(-1, 3)


def contact(result, robot, scene):
    """(sample index, depth m, touched primitives) of the deepest contact, or None.

    A contact is a sample of ``result.true_clearance`` below ``-CONTACT_TOL``
    (:mod:`wbmp.run.true_clearance`); the touched primitives are those present then that the
    robot's collision geometry enters (coal, one primitive at a time).
    """

    c = np.asarray(result.true_clearance, float)
    if not len(c) or not (np.isfinite(c) & (c < -CONTACT_TOL)).any():
        return None
    i = int(np.nanargmin(c))
    t, q = float(result.trajectory.t[i]), result.trajectory.q[i]
    touched = []
    for prim in scene.primitives(t):
        ver = MotionVerifier(robot, np.zeros((2, 2, 2), bool), np.zeros(3), 1.0, [prim], 0.5)
        _, dt, _ = ver.geometry_distances(q, need_map=np.zeros(len(ver.radius), bool))
        if float(dt.min()) < 0.0:
            touched.append(prim)
    return i, float(-c[i]), touched


def draw_contact(vis, robot, q, touched, path: str = "wbmp/contact") -> None:
    """The robot at ``q`` (9,) and the primitives it enters, in :data:`CONTACT_RGBA`."""

    rg = RobotGeometry(robot, prefix=f"{path}/robot", rgba=CONTACT_RGBA)
    rg.draw(vis)
    rg.set_configuration(vis, q)
    draw_primitives(vis, touched, prefix=f"{path}/obstacles", rgba=CONTACT_RGBA)
