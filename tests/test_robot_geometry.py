"""Collision geometry, spheres, home/random configurations and sensor frames."""

import math

import coal
import numpy as np
import pinocchio as pin
import pytest

from wbmp.robot import load_robot

ARM_GROUPS = ("ulm_link2", "ulm_link3", "ulm_wrist", "ulm_tool")


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def _fibonacci_sphere(n):
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = k * math.pi * (3 - math.sqrt(5))
    r = np.sqrt(1 - z**2)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def surface_points(geom, n=400):
    """Points (N, 3) on the surface of a coal Box / Capsule / Sphere, in its own frame."""
    rng = np.random.default_rng(0)
    if isinstance(geom, coal.Sphere):
        return geom.radius * _fibonacci_sphere(n)
    if isinstance(geom, coal.Capsule):
        r, h = geom.radius, geom.halfLength
        ang = rng.uniform(0, 2 * math.pi, n)
        z = rng.uniform(-h, h, n)
        side = np.column_stack([r * np.cos(ang), r * np.sin(ang), z])
        cap = r * _fibonacci_sphere(n)
        cap[:, 2] += np.where(cap[:, 2] >= 0, h, -h)
        ends = np.array([[0, 0, h + r], [0, 0, -h - r], [r, 0, h], [-r, 0, -h]])
        return np.vstack([side, cap, ends])
    if isinstance(geom, coal.Box):
        half = np.asarray(geom.halfSide)
        pts = rng.uniform(-1, 1, (n, 3))
        face = rng.integers(0, 3, n)
        pts[np.arange(n), face] = np.sign(rng.uniform(-1, 1, n))
        corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)])
        return np.vstack([pts, corners]) * half
    raise AssertionError(f"unexpected geometry {type(geom).__name__}")


def world_surface(robot, q):
    """{group: (N, 3) world points on that collision geometry} at q."""
    pin.updateGeometryPlacements(
        robot.model, robot.data, robot.collision_model, robot.collision_data, q
    )
    out = {}
    for g, M in zip(robot.collision_model.geometryObjects, robot.collision_data.oMg, strict=True):
        local = surface_points(g.geometry)
        out[g.name.removesuffix("_capsule")] = local @ M.rotation.T + M.translation
    return out


def test_capsules_are_loaded_as_capsules(robot):
    kinds = {g.name: type(g.geometry) for g in robot.collision_model.geometryObjects}
    assert kinds["base_box"] is coal.Box
    for name in ("ulm_column", "ulm_link1", "ulm_link2", "ulm_link3", "ulm_tool"):
        assert kinds[f"{name}_capsule"] is coal.Capsule
    radii = {
        g.name: g.geometry.radius
        for g in robot.collision_model.geometryObjects
        if isinstance(g.geometry, coal.Capsule)
    }
    assert all(radii[f"{n}_capsule"] >= 0.05 for n in ("ulm_link1", "ulm_link2", "ulm_link3"))
    assert radii["ulm_tool_capsule"] >= 0.04


def test_capsules_span_consecutive_joint_origins(robot):
    """Each arm capsule's axis runs between the joint origins of its link (docs/design.md §2)."""
    rng = np.random.default_rng(5)
    q = np.r_[1.0, -2.0, 0.3, rng.uniform(robot.lower[3:], robot.upper[3:])]
    pin.updateGeometryPlacements(
        robot.model, robot.data, robot.collision_model, robot.collision_data, q
    )
    origin = {f: robot.fk(q, f)[:3, 3] for f in ("ulm_base", "ulm_link1", "ulm_link2")}
    origin |= {f: robot.fk(q, f)[:3, 3] for f in ("ulm_link3", "ulm_link4", "ulm_tool")}
    spans = {
        "ulm_column_capsule": ("ulm_base", "ulm_link1"),
        "ulm_link1_capsule": ("ulm_link1", "ulm_link2"),
        "ulm_link2_capsule": ("ulm_link2", "ulm_link3"),
        "ulm_link3_capsule": ("ulm_link3", "ulm_link4"),
        "ulm_tool_capsule": ("ulm_link4", "ulm_tool"),
    }
    for g, M in zip(robot.collision_model.geometryObjects, robot.collision_data.oMg, strict=True):
        if g.name not in spans:
            continue
        h = g.geometry.halfLength
        ends = sorted([M.act(np.array([0, 0, -h])), M.act(np.array([0, 0, h]))], key=tuple)
        want = sorted([origin[f] for f in spans[g.name]], key=tuple)
        np.testing.assert_allclose(ends, want, atol=1e-9, err_msg=g.name)


def test_spheres_cover_the_collision_geometry(robot):
    """Every sampled surface point of each link's geometry lies in a sphere of its group.

    The base box is exempt: the planner guards it with the footprint circles.
    """
    groups = np.array(robot.sphere_groups)
    rng = np.random.default_rng(6)
    for _ in range(5):
        q = np.r_[rng.uniform(-3, 3, 2), rng.uniform(-np.pi, np.pi), rng.uniform(-3, 3, 6)]
        centres = robot.sphere_centres(q)
        for group, pts in world_surface(robot, q).items():
            if group == "base_box":
                continue
            sel = groups == group
            assert sel.any(), f"no spheres for {group}"
            d = np.linalg.norm(pts[:, None, :] - centres[sel][None], axis=-1)
            slack = (robot.sphere_radii[sel][None] - d).max(axis=1)
            assert slack.min() >= -1e-9, f"{group}: point {slack.min():.4f} m outside"


def test_footprint_circles_cover_the_outline(robot):
    lo, hi = robot.base_box
    circles = robot.footprint_circles
    assert circles.shape[1] == 3 and len(circles) >= 4
    t = np.linspace(0, 1, 400)
    corners = [(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])]
    pts = np.vstack(
        [
            np.column_stack([x0 + t * (x1 - x0), y0 + t * (y1 - y0)])
            for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1], strict=True)
        ]
    )
    d = np.linalg.norm(pts[:, None, :] - circles[None, :, :2], axis=-1)
    assert np.all((d <= circles[None, :, 2] + 1e-12).any(axis=1))
    # centres lie on the outline
    on_x = np.isclose(circles[:, 0], lo[0]) | np.isclose(circles[:, 0], hi[0])
    on_y = np.isclose(circles[:, 1], lo[1]) | np.isclose(circles[:, 1], hi[1])
    assert np.all(on_x | on_y)


def test_base_box_matches_table_1_2(robot):
    lo, hi = robot.base_box
    np.testing.assert_allclose(hi - lo, [1.025, 0.68, 0.44], atol=1e-12)
    np.testing.assert_allclose(lo, [-0.44, -0.34, 0.0])
    box = next(g for g in robot.collision_model.geometryObjects if g.name == "base_box")
    np.testing.assert_allclose(2 * np.asarray(box.geometry.halfSide), hi - lo, atol=1e-12)
    assert robot.wheel_radius == pytest.approx(0.125)


@pytest.mark.parametrize("base", [(0.0, 0.0, 0.0), (2.0, -1.0, 2.5)])
def test_home_is_tucked_and_collision_free(robot, base):
    q = robot.home(base=base)
    assert q.shape == (9,) and robot.within_limits(q)
    assert not robot.self_collision(q)
    lo, hi = robot.base_box
    Tb = robot.fk(q, "base_link")
    surf = world_surface(robot, q)
    pts = np.vstack([surf[g] for g in ARM_GROUPS] + [robot.tool_pose(q)[:3, 3][None]])
    local = (pts - Tb[:3, 3]) @ Tb[:3, :3]
    assert np.all(local[:, :2] >= lo[:2]) and np.all(local[:, :2] <= hi[:2])  # footprint
    assert np.all(local[:, 2] > hi[2])  # above the base box
    # the arm spheres (moving links) clear the box too
    cb = (robot.sphere_centres(q) - Tb[:3, 3]) @ Tb[:3, :3]
    arm = np.isin(robot.sphere_groups, ARM_GROUPS)
    assert np.all(cb[arm, 2] - robot.sphere_radii[arm] > hi[2])


def test_self_collision_detects_a_folded_arm(robot):
    """Sanity: the coal pairs do fire (tool folded back into the column/base)."""
    rng = np.random.default_rng(7)
    hits = sum(
        robot.self_collision(np.r_[0, 0, 0, rng.uniform(robot.lower[3:], robot.upper[3:])])
        for _ in range(100)
    )
    assert 0 < hits < 100


def test_random_configuration_is_seeded_within_limits_and_free(robot):
    a = [robot.random_configuration(np.random.default_rng(42)) for _ in range(2)]
    np.testing.assert_array_equal(a[0], a[1])
    rng = np.random.default_rng(3)
    bounds = ((1.0, 2.0), (3.0, 4.0))
    for _ in range(30):
        q = robot.random_configuration(rng, base_bounds=bounds)
        assert robot.within_limits(q)
        assert not robot.self_collision(q)
        assert 1.0 <= q[0] <= 3.0 and 2.0 <= q[1] <= 4.0 and -np.pi <= q[2] < np.pi


def test_kinect_optical_frame_looks_forward_down(robot):
    for th in (0.0, 1.2, -2.8):
        q = robot.home(base=(1.0, 2.0, th))
        T = robot.camera_pose(q)
        R_base = robot.fk(q, "base_link")[:3, :3]
        x_b, y_b, z_b = R_base.T
        pitch = math.radians(20)
        fwd_down = math.cos(pitch) * x_b - math.sin(pitch) * z_b
        np.testing.assert_allclose(T[:3, 2], fwd_down, atol=1e-12)  # z: forward, 20° down
        np.testing.assert_allclose(T[:3, 0], -y_b, atol=1e-12)  # x: to the right
        assert T[:3, 1] @ z_b < 0  # y: down
        mount = robot.fk(q, "base_link") @ np.array([0.50, 0.0, 0.90, 1.0])
        np.testing.assert_allclose(T[:3, 3], mount[:3], atol=1e-12)
    k = robot.kinect
    assert (k.width, k.height, k.min_range, k.max_range) == (640, 480, 0.8, 4.0)
    assert k.fx == pytest.approx(525) and k.cx == pytest.approx(319.5)


def test_sonar_table_conversion(robot):
    s = robot.sonars
    assert s.shape == (24, 4)
    # Table 3.3 row 4: X = 586, Y (up) = 428.5, Z (right) = -178.46, theta = 0
    np.testing.assert_allclose(s[3], [0.586, 0.17846, 0.4285, 0.0], atol=1e-12)
    # row 1 sits on the left (y > 0) and looks left; row 12 on the right, looks right
    assert s[0, 1] > 0 and s[0, 3] == pytest.approx(math.pi / 2)
    assert s[11, 1] < 0 and s[11, 3] == pytest.approx(3 * math.pi / 2)
    # every sensor looks outward from the centre of the belt
    centre = np.array([(0.586 - 0.140) / 2, 0.0])
    heading = np.column_stack([np.cos(s[:, 3]), np.sin(s[:, 3])])
    assert np.all(np.einsum("ij,ij->i", heading, s[:, :2] - centre) > 0)


def test_sonar_table_mirror_symmetry_and_its_two_exceptions(robot):
    """Table 3.3 is left/right symmetric except sensor 1's X and sensor 8's Z.

    Mirror pairs (i, 13 - i) front and (i, 37 - i) rear: same x, opposite y,
    opposite yaw. The two printed exceptions are the misprints noted in the
    README (sensor 1 X 285.96 -> 485.96, sensor 8 Z 60 -> 90); the model keeps
    the printed values.
    """
    s = robot.sonars
    pairs = [(i, 13 - i) for i in range(1, 7)] + [(i, 37 - i) for i in range(13, 19)]
    bad = set()
    for a, b in pairs:
        pa, pb = s[a - 1], s[b - 1]
        if not np.isclose(pa[0], pb[0]):
            bad.add((a, "x"))
        if not np.isclose(pa[1], -pb[1]):
            bad.add((a, "y"))
        assert math.isclose(math.remainder(pa[3] + pb[3], 2 * math.pi), 0.0, abs_tol=1e-9), (
            f"yaw {a}/{b}"
        )
    assert bad == {(1, "x"), (5, "y")}
    assert s[0, 0] == pytest.approx(0.28596) and s[11, 0] == pytest.approx(0.48596)
    assert s[7, 1] == pytest.approx(-0.060) and s[4, 1] == pytest.approx(0.090)
    # the rear row has the ±30/±90 mm spacing the front row breaks at sensor 8
    np.testing.assert_allclose(sorted(s[16:20, 1]), [-0.09, -0.03, 0.03, 0.09])
