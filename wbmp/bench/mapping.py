"""Mapping benchmark: one simulated 640x480 Kinect frame into an 8 x 6 x 2 m map at 5 cm.

Goals (issue 3): <= 50 ms to integrate a frame, <= 100 ms to rebuild the SDF,
on one core. Figures are medians over ``repeats`` runs.
"""

from __future__ import annotations

import time

import numpy as np

from wbmp.perception.camera import KinectIntrinsics, KinectNoise
from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.primitives import Box, Cylinder, Sphere
from wbmp.perception.sdf import SignedDistanceField
from wbmp.perception.simulate import render_depth
from wbmp.perception.world_map import sdf_mask
from wbmp.transforms import make_transform, rot_y, rot_z


def bench_scene(n: int = 12, seed: int = 0) -> list:
    """``n`` random boxes, cylinders and spheres in an 8 x 6 m room."""
    rng = np.random.default_rng(seed)
    prims = []
    for i in range(n):
        T = make_transform(
            rot_z(rng.uniform(0, np.pi)),
            [rng.uniform(1.5, 7.5), rng.uniform(0.5, 5.5), rng.uniform(0.3, 1.2)],
        )
        kind = i % 3
        if kind == 0:
            prims.append(Box(rng.uniform(0.2, 1.0, 3), T))
        elif kind == 1:
            prims.append(Cylinder(rng.uniform(0.1, 0.3), rng.uniform(0.5, 1.8), T))
        else:
            prims.append(Sphere(rng.uniform(0.15, 0.4), T))
    return prims


def bench_camera() -> np.ndarray:
    """Optical-frame pose at (0.8, 3, 0.9) m looking along +x, pitched 20 degrees down."""
    R0 = np.column_stack([[0, -1, 0], [0, 0, -1], [1, 0, 0]])  # optical axes in world
    return make_transform(rot_y(np.deg2rad(20.0)) @ R0, [0.8, 3.0, 0.9])


def _median_ms(fn, repeats: int) -> float:
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts) * 1e3)


def run_mapping_benchmark(repeats: int = 7) -> dict:
    """Median timings in ms: render, integrate one frame, rebuild the SDF.

    Returns
    -------
    dict with ``render_ms``, ``integrate_ms``, ``sdf_ms``, ``voxels``, ``valid_pixels``,
    ``occupied``, ``primitives`` and the goals ``integrate_goal_ms`` (50), ``sdf_goal_ms`` (100).
    """
    intr = KinectIntrinsics()
    prims, T = bench_scene(), bench_camera()
    depth = render_depth(prims, T, intr, noise=KinectNoise(), seed=0)
    render_ms = _median_ms(lambda: render_depth(prims, T, intr, noise=KinectNoise()), repeats)
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [8, 6, 2]], 0.05)
    integrate_ms = _median_ms(lambda: grid.integrate_depth(depth, intr, T, 0.05), repeats)
    mask = sdf_mask(grid, "free")
    sdf_ms = _median_ms(
        lambda: SignedDistanceField.from_occupancy(mask, grid.origin, grid.resolution), repeats
    )
    return {
        "render_ms": render_ms,
        "integrate_ms": integrate_ms,
        "sdf_ms": sdf_ms,
        "voxels": int(np.prod(grid.shape)),
        "valid_pixels": int((depth > 0).sum()),
        "occupied": int(mask.sum()),
        "primitives": len(prims),
        "integrate_goal_ms": 50.0,
        "sdf_goal_ms": 100.0,
    }
