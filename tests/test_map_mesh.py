"""The map mesh in columns built on demand gives the whole mesh's distances, bit for bit."""

from __future__ import annotations

import coal
import numpy as np
import pytest

from wbmp.planning.verify.coal_check import MotionVerifier, bounding_radius, voxel_mesh
from wbmp.planning.verify.map_mesh import TiledMapMesh, face_quads
from wbmp.robot import load_robot

RES, ORIGIN = 0.05, np.array([-1.0, -0.5, 0.0])


def _room(scatter=True):
    """A 6 × 5 × 2 m room: walls, a table across two columns, a pillar, scattered voxels."""
    mask = np.zeros((120, 100, 40), bool)
    mask[:2], mask[-2:], mask[:, :2], mask[:, -2:] = True, True, True, True
    mask[40:70, 30:50, 13:15] = True  # a table top at 0.65-0.75 m
    mask[90:94, 70:74, :] = True  # a pillar
    if scatter:
        mask |= np.random.default_rng(4).random(mask.shape) < 0.0005
    return mask


def _poses(rng, n):
    """Random poses over the room (positions m, rotations), some inside obstacles."""
    out = []
    for _ in range(n):
        p = ORIGIN + rng.uniform([0.0, 0.0, 0.0], [6.0, 5.0, 2.0])
        q = rng.normal(size=4)
        R = coal.Quaternion(*(q / np.linalg.norm(q))).toRotationMatrix()
        out.append(coal.Transform3s(R, p))
    return out


@pytest.fixture(scope="module")
def room():
    mask = _room()
    return mask, voxel_mesh(mask, ORIGIN, RES)


@pytest.mark.parametrize(
    "shape", [coal.Capsule(0.08, 0.4), coal.Box(0.3, 0.2, 0.5), coal.Sphere(0.12)]
)
def test_column_distances_equal_the_whole_mesh(room, shape):
    mask, whole = room
    tiled = TiledMapMesh(mask, ORIGIN, RES, whole_max_tiles=0)  # by columns
    req, far, r = coal.DistanceRequest(), 0.5, bounding_radius(shape)
    rng = np.random.default_rng(11)
    near = contact = 0
    for tf in _poses(rng, 300):
        ref = min(
            far, coal.distance(shape, tf, whole, coal.Transform3s(), req, coal.DistanceResult())
        )
        d = tiled.distance(shape, tf, r, far, req)
        assert d == ref  # bit for bit: the same triangles, the same coal calls
        near += 0 < ref < far
        contact += ref < 0
    assert near > 30 and contact > 3  # both cases were met


def test_columns_are_built_only_near_the_queries():
    tiled = TiledMapMesh(_room(scatter=False), ORIGIN, RES, whole_max_tiles=0)
    assert tiled.built() == 0  # nothing before a query
    shape, req = coal.Capsule(0.08, 0.4), coal.DistanceRequest()
    tf = coal.Transform3s(np.eye(3), ORIGIN + [2.75, 2.0, 1.2])  # above the table, away from walls
    d = tiled.distance(shape, tf, bounding_radius(shape), 0.5, req)
    assert d == pytest.approx(1.2 - 0.75 - 0.28, abs=1e-9)  # capsule end 0.28 m below its centre
    n_cols = tiled.n_tiles[0] * tiled.n_tiles[1]
    assert 0 < tiled.built() <= 4 < n_cols


def test_a_small_map_is_measured_on_the_whole_mesh():
    """A room of few columns answers from one BVH: the same distance, no column built."""
    small = TiledMapMesh(_room(scatter=False), ORIGIN, RES)
    tiled = TiledMapMesh(_room(scatter=False), ORIGIN, RES, whole_max_tiles=0)
    assert not small.by_columns and tiled.by_columns
    shape, req = coal.Capsule(0.08, 0.4), coal.DistanceRequest()
    tf = coal.Transform3s(np.eye(3), ORIGIN + [2.75, 2.0, 1.2])
    r = bounding_radius(shape)
    assert small.distance(shape, tf, r, 0.5, req) == tiled.distance(shape, tf, r, 0.5, req)
    assert small.built() == 0


def test_the_whole_mesh_is_voxel_mesh(room):
    """The verifier's whole mesh is the one voxel_mesh builds: same rectangles, same distances."""
    mask, whole = room
    quads = face_quads(mask)
    assert len(quads) > 100
    robot = load_robot()
    ver = MotionVerifier(robot, mask, ORIGIN, RES)
    assert ver.map_mesh.built() == 0  # the verifier builds no mesh up front
    req = coal.DistanceRequest()
    for tf in _poses(np.random.default_rng(5), 40):
        shape = coal.Sphere(0.1)
        a = coal.distance(shape, tf, whole, coal.Transform3s(), req, coal.DistanceResult())
        b = coal.distance(shape, tf, ver.mesh, coal.Transform3s(), req, coal.DistanceResult())
        assert a == b
