"""The verifier's sweep: skipping never changes a minimum, and planted contacts are caught.

Facts checked against exhaustive computations: every (sample, geometry) measured
with coal (no broad phase, no skipping), pinocchio's own geometry placements
and self distances, coal against the true box of a voxel-aligned obstacle, and
points sampled on the geometry for the travel bound.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest

from wbmp.perception.primitives import Box
from wbmp.planning.core.kin import planner_kinematics
from wbmp.planning.verify.batch_fk import BatchKinematics, displacement_bound
from wbmp.planning.verify.coal_check import (
    MotionVerifier,
    decimate,
    densify,
    point_travel,
    resample,
)
from wbmp.robot import load_robot

RES = 0.05
ORIGIN = np.array([0.0, 0.0, 0.0])
SHAPE = (80, 80, 40)  # 4 x 4 x 2 m


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def box_mask(boxes):
    """Occupancy (SHAPE) of voxel-aligned boxes given as (i0, i1, j0, j1, k0, k1) voxel ranges."""
    mask = np.zeros(SHAPE, bool)
    for i0, i1, j0, j1, k0, k1 in boxes:
        mask[i0:i1, j0:j1, k0:k1] = True
    return mask


def coal_box(i0, i1, j0, j1, k0, k1):
    """The true box (coal shape, placement) covered by voxels [i0, i1) x [j0, j1) x [k0, k1)."""
    lo = ORIGIN + RES * np.array([i0, j0, k0])
    hi = ORIGIN + RES * np.array([i1, j1, k1])
    return coal.Box(*(hi - lo)), coal.Transform3s(np.eye(3), (lo + hi) / 2)


def motion(robot, waypoints, n=60):
    """Piecewise-linear motion (K, 9) through configurations ``waypoints``."""
    W = np.asarray(waypoints, float)
    t = np.linspace(0, 1, n)[:, None]
    return np.concatenate([W[k] + t * (W[k + 1] - W[k]) for k in range(len(W) - 1)])


def brute_force(robot, ver, S):
    """(map, self) minima over samples S: every geometry measured at every sample."""
    gm, gd = robot.collision_model, pin.GeometryData(robot.collision_model)
    req, dm, ds = coal.DistanceRequest(), ver.far, ver.far
    for q in S:
        pin.computeDistances(robot.model, robot.data, gm, gd, q)
        ds = min(ds, min(r.min_distance for r in gd.distanceResults))
        for k, g in enumerate(gm.geometryObjects):
            m = gd.oMg[k]
            idx = np.floor((m.translation - ver.origin) / ver.res).astype(int)
            if np.all(idx >= 0) and np.all(idx < SHAPE) and ver.mask[tuple(idx)]:
                dm = min(dm, -ver.res)
                continue
            tf = coal.Transform3s(m.rotation, m.translation)
            d = coal.distance(
                g.geometry, tf, ver.mesh, coal.Transform3s(), req, coal.DistanceResult()
            )
            dm = min(dm, d)
    return dm, ds


def test_batch_placements_equal_pinocchio(robot):
    rng = np.random.default_rng(0)
    Q = np.array([robot.random_configuration(rng, base_bounds=[[0, 0], [4, 4]]) for _ in range(20)])
    R, P = BatchKinematics(robot).geometry_placements(Q)
    gm, gd = robot.collision_model, pin.GeometryData(robot.collision_model)
    for i, q in enumerate(Q):
        pin.updateGeometryPlacements(robot.model, robot.data, gm, gd, q)
        for k, m in enumerate(gd.oMg):
            np.testing.assert_allclose(R[i, k], m.rotation, atol=1e-12)
            np.testing.assert_allclose(P[i, k], m.translation, atol=1e-12)
    C = BatchKinematics(robot).sphere_centres(Q)
    np.testing.assert_allclose(C, planner_kinematics(robot).sphere_centres_batch(Q), atol=1e-12)


def test_displacement_bound_covers_every_point_of_the_geometry(robot):
    rng = np.random.default_rng(1)
    q0 = robot.random_configuration(rng, base_bounds=[[0, 0], [4, 4]])
    Q = np.stack([q0, q0 + rng.normal(0, 0.05, 9)])
    ver = MotionVerifier(robot, np.zeros((2, 2, 2), bool), ORIGIN, RES)
    R, P = ver.kin.geometry_placements(Q)
    bound = displacement_bound(R, P, ver.radius)[0]
    u = rng.normal(size=(2000, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    for k, r in enumerate(ver.radius):
        pts = u * r * rng.uniform(0, 1, (len(u), 1)) ** (1 / 3)  # inside the bounding ball
        moved = np.linalg.norm((pts @ R[1, k].T + P[1, k]) - (pts @ R[0, k].T + P[0, k]), axis=1)
        assert moved.max() <= bound[k] + 1e-12
        assert moved.max() >= 0.5 * bound[k]  # and not vacuous


def test_point_travel_bounds_the_sphere_centres(robot):
    rng = np.random.default_rng(2)
    Q = densify(
        robot, motion(robot, [robot.home((1, 1, 0)), robot.random_configuration(rng)], 5), 0.02
    )
    C = planner_kinematics(robot).sphere_centres_batch(Q)
    move = np.linalg.norm(np.diff(C, axis=0), axis=2).max(axis=1)
    assert np.all(point_travel(robot, Q) >= move - 1e-12)
    assert point_travel(robot, Q).max() <= 0.02 + 1e-9


def test_resample_equals_densify_of_decimate(robot):
    """The verifier's one-pass resampling gives the samples of the two-pass one, on a
    motion with a slow stretch (decimated) and fast ones (subdivided)."""
    rng = np.random.default_rng(6)
    q0 = robot.home((1, 1, 0))
    near = q0 + np.r_[0.1, 0.05, 0.1, np.full(6, 0.1)]  # 400 samples over a few cm
    W = [near] + [robot.random_configuration(rng) for _ in range(2)]
    Q = np.concatenate([motion(robot, [q0, near], 400), motion(robot, W, 7)])
    S = resample(robot, Q, 0.02)
    ref = densify(robot, decimate(robot, Q, 0.02), 0.02)
    assert S.shape == ref.shape and len(decimate(robot, Q[:400], 0.02)) < 100
    np.testing.assert_allclose(S, ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", [3, 4, 5])
def test_sweep_minima_equal_brute_force(robot, seed):
    """Random motions through a cluttered room: the skipping sweep finds the exhaustive minima."""
    rng = np.random.default_rng(seed)
    boxes = [(30, 46, 30, 42, 0, 15), (10, 12, 0, 80, 0, 40), (50, 60, 55, 58, 10, 30)]
    ver = MotionVerifier(robot, box_mask(boxes), ORIGIN, RES)
    bb = [[1.2, 0.9], [3.0, 3.2]]
    W = [robot.random_configuration(rng, base_bounds=bb) for _ in range(3)]
    rep = ver.verify(motion(robot, W, 40))
    dm, ds = brute_force(robot, ver, rep.samples)
    assert rep.min_clearance_map == pytest.approx(dm, abs=1e-9)
    assert rep.min_clearance_self == pytest.approx(ds, abs=1e-9)
    assert rep.ok == (dm >= -1e-3 and ds >= -1e-3)


def test_tool_swept_through_a_thin_board_is_caught(robot):
    """The tool swings through a 5 cm board while the base parks 0.11 m from a wall.

    The wall fixes a small running minimum early and the board is far from every
    geometry origin but the tool's; the sweep must still measure the tool there.
    """
    q0 = robot.home((1.0, 2.0, 0.0))
    q0[3:] = [0.0, 1.1, 0.0, 0.0, -0.9, 0.0]  # arm reaching forward, 0.45 m from its column
    q1 = q0.copy()
    q1[3] = -1.5  # the first arm joint swings the tool towards -y
    gm, gd = robot.collision_model, pin.GeometryData(robot.collision_model)
    tool = [g.name for g in gm.geometryObjects].index("ulm_tool_capsule")
    path = densify(robot, np.stack([q0, q1]), 0.02)
    pin.updateGeometryPlacements(robot.model, robot.data, gm, gd, path[len(path) // 2])
    i, j, k = np.floor((gd.oMg[tool].translation - ORIGIN) / RES).astype(int)
    board = (i - 4, i + 4, j, j + 1, k - 4, k + 4)  # one voxel thick, across the tool's arc
    wall = (0, 80, int(np.ceil((2.0 + 0.34 + 0.11) / RES)), 80, 0, 40)  # 0.11 m beside the base
    ver = MotionVerifier(robot, box_mask([wall, board]), ORIGIN, RES)
    rep = ver.verify(np.stack([q0, q1]))
    dm, ds = brute_force(robot, ver, rep.samples)
    assert dm < 0 < ds and not rep.ok
    assert rep.min_clearance_map == pytest.approx(dm, abs=1e-9)
    # independent: at the worst sample the tool touches the true board
    pin.updateGeometryPlacements(robot.model, robot.data, gm, gd, rep.samples[rep.worst_sample])
    m = gd.oMg[tool]
    shape, tf = coal_box(*board)
    tool_tf = coal.Transform3s(m.rotation, m.translation)
    req, res = coal.CollisionRequest(), coal.CollisionResult()
    assert coal.collide(gm.geometryObjects[tool].geometry, tool_tf, shape, tf, req, res)
    # and without the board the same motion is clear, with the wall as its minimum
    clear = MotionVerifier(robot, box_mask([wall]), ORIGIN, RES).verify(np.stack([q0, q1]))
    assert clear.ok and clear.min_clearance_map == pytest.approx(0.11, abs=0.01)


def test_truth_minimum_equals_brute_force(robot):
    """The truth channel (primitives, no map) finds the exhaustive minimum over its samples."""
    prims = [
        Box(size=[0.6, 0.6, 0.75], T=_pose(2.0, 2.0, 0.375)),
        Box(size=[0.05, 1.0, 1.5], T=_pose(2.8, 1.2, 0.75)),
    ]
    ver = MotionVerifier(robot, np.zeros((1, 1, 1), bool), ORIGIN, RES, prims, check_self=False)
    rng = np.random.default_rng(6)
    W = [robot.random_configuration(rng, base_bounds=[[0.8, 0.8], [1.3, 3.0]]) for _ in range(3)]
    rep = ver.verify(motion(robot, W, 40))
    gm, gd = robot.collision_model, pin.GeometryData(robot.collision_model)
    best = ver.far
    for q in rep.samples:
        pin.updateGeometryPlacements(robot.model, robot.data, gm, gd, q)
        for k, g in enumerate(gm.geometryObjects):
            tf = coal.Transform3s(gd.oMg[k].rotation, gd.oMg[k].translation)
            for shape, ptf in ver.prims:
                res = coal.DistanceResult()
                best = min(
                    best, coal.distance(g.geometry, tf, shape, ptf, coal.DistanceRequest(), res)
                )
    assert best < ver.far  # the motion passes near the boxes
    assert rep.min_clearance_truth == pytest.approx(best, abs=1e-9)


def _pose(x, y, z):
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


def test_broad_phase_bounds_never_exceed_coal(robot):
    """Every broad-phase lower bound is at most the coal distance it stands for (not vacuous)."""
    from wbmp.planning.verify import sweep

    boxes = [(30, 46, 30, 42, 0, 15), (10, 12, 0, 80, 0, 40), (50, 60, 55, 58, 10, 30)]
    ver = MotionVerifier(robot, box_mask(boxes), ORIGIN, RES)
    rng = np.random.default_rng(7)
    Q = np.array(
        [robot.random_configuration(rng, base_bounds=[[0.9, 0.6], [3.2, 3.4]]) for _ in range(40)]
    )
    R, P = ver.kin.geometry_placements(Q)
    lower = sweep.map_lower_bound(P, ver.radius, ver.edt, ORIGIN, RES)
    gm, req = robot.collision_model, coal.DistanceRequest()
    gaps = []
    for j in range(len(Q)):
        for k, g in enumerate(gm.geometryObjects):
            tf = coal.Transform3s(R[j, k], P[j, k])
            d = coal.distance(
                g.geometry, tf, ver.mesh, coal.Transform3s(), req, coal.DistanceResult()
            )
            if d > 0:
                assert lower[j, k] <= d + 1e-12
                gaps.append(d - lower[j, k])
    assert np.min(gaps) < 0.1  # the bound is close for some parts


def test_broad_phase_from_the_sdf_equals_the_distance_transform(robot):
    """Given the map's SDF instead of a distance transform, the verifier finds the same minima."""
    from wbmp.perception.sdf import SignedDistanceField

    mask = box_mask([(30, 46, 30, 42, 0, 15), (10, 12, 0, 80, 0, 40)])
    sdf = SignedDistanceField.from_occupancy(mask, ORIGIN, RES)
    a = MotionVerifier(robot, mask, ORIGIN, RES)  # scipy EDT of the mask
    b = MotionVerifier(robot, mask, ORIGIN, RES, sdf=sdf.values)
    np.testing.assert_allclose(b.edt[~mask], a.edt[~mask], atol=1e-12)  # free voxels
    rng = np.random.default_rng(8)
    W = [robot.random_configuration(rng, base_bounds=[[1.2, 0.9], [3.0, 3.2]]) for _ in range(3)]
    ra, rb = a.verify(motion(robot, W, 40)), b.verify(motion(robot, W, 40))
    assert rb.min_clearance_map == ra.min_clearance_map
    assert rb.min_clearance_self == ra.min_clearance_self
