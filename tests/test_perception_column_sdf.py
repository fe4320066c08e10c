"""The SDF of an extruded 2-D map from 2-D transforms equals a 3-D EDT of the same voxels."""

import numpy as np
from scipy import ndimage

from wbmp.perception.column_sdf import column_signed_distance, column_types
from wbmp.perception.rosmap import read_map
from wbmp.problem import load_problem

RES = 0.05


def edt_sdf(mask, res):
    """Reference: scipy's 3-D EDT of the voxels (free: to occupied, occupied: to free)."""
    out = ndimage.distance_transform_edt(~mask)
    inside = ndimage.distance_transform_edt(mask)
    return np.where(mask, -inside * res + 0.5 * res, out * res - 0.5 * res)


def tb3_window(shape=(90, 70)):
    """A window of the real TurtleBot3 world map: (nx, ny) state, 1 occupied."""
    from pathlib import Path

    rmap = read_map(Path(__file__).parent / "data/maps/tb3_world/map.yaml")
    st = rmap.state()
    i0, j0 = 150, 150
    return st[i0 : i0 + shape[0], j0 : j0 + shape[1]]


def extrude(state2d, nz, wall_layers, unknown_occupied=False):
    mask = np.zeros(state2d.shape + (nz,), bool)
    mask[state2d == 1, :wall_layers] = True
    if unknown_occupied:
        mask[state2d == -1, 1:] = True  # unknown counts above the floor layer
    return mask


def test_extruded_map_equals_3d_edt_within_half_a_voxel():
    st = tb3_window()
    assert (st == 1).sum() > 100 and (st == 0).sum() > 1000
    # walls lower than the grid: the field above them is sqrt(d2^2 + dz^2)
    mask = extrude(st, nz=30, wall_layers=16)
    got = column_signed_distance(mask, RES)
    ref = edt_sdf(mask, RES)
    assert got is not None
    assert np.abs(got - ref).max() <= 0.5 * RES
    assert np.array_equal(got, ref)  # in fact exact: both are centre-to-centre distances


def test_above_a_wall_and_inside_it_compose_2d_and_height():
    st = np.zeros((40, 40), np.int8)
    st[15:25, 18:22] = 1  # one 0.5 x 0.2 m wall, 10 layers (0.5 m) high, grid 1.0 m high
    mask = extrude(st, nz=20, wall_layers=10)
    v = column_signed_distance(mask, RES)
    d2 = ndimage.distance_transform_edt(st != 1)  # 2-D distance to the wall's cells (voxels)
    i, j, k = 20, 30, 15  # beside and above the wall
    assert np.isclose(v[i, j, k], (np.hypot(d2[i, j], k - 9) - 0.5) * RES)
    depth2 = ndimage.distance_transform_edt(st == 1)  # 2-D interior depth
    i, j, k = 20, 19, 3  # inside, low: the side is nearer than the top
    assert np.isclose(v[i, j, k], (0.5 - min(depth2[i, j], 10 - k)) * RES)
    i, j, k = 20, 20, 9  # inside, top layer: the top is nearest
    assert np.isclose(v[i, j, k], -0.5 * RES)


def test_mixed_profiles_and_boxes_equal_3d_edt():
    st = tb3_window((60, 50))
    st = st.copy()
    st[5:15, 5:12] = -1  # an unknown patch
    mask = extrude(st, nz=24, wall_layers=24, unknown_occupied=True)
    mask[30:38, 20:26, :15] = True  # an upright table-like box
    mask[40:44, 30:33, 8:12] = True  # a floating shelf board
    got = column_signed_distance(mask, RES)
    assert got is not None
    assert np.array_equal(got, edt_sdf(mask, RES))


def test_irregular_masks_are_left_to_the_3d_transform():
    rng = np.random.default_rng(0)
    mask = rng.random((20, 20, 20)) < 0.2  # every column different
    assert column_types(mask) is None
    assert column_signed_distance(mask, RES) is None


def test_world_of_a_ros_map_problem_uses_the_exact_field():
    from pathlib import Path

    from wbmp.perception import build_world
    from wbmp.perception.world_map import sdf_mask

    problem = load_problem(Path(__file__).parent / "data/perception_problems/ros_map.yaml")
    world = build_world(problem)
    mask = sdf_mask(world.grid, world.unknown_as)
    assert np.array_equal(world.sdf.values, edt_sdf(mask, problem.world.resolution))
