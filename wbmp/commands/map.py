"""``wbmp map build PROBLEM.yaml -o map.npz [--pgm out.yaml] [--html map.html]``.

Builds the occupancy map and SDF a problem implies (:func:`wbmp.perception.build_world`),
saves them to one versioned ``.npz`` map file (:mod:`wbmp.perception.mapfile`: occupancy,
SDF, base costmap, bounds, resolution, source hashes) that problems use as
``world.map``, optionally a map_saver PGM + YAML slice of the base's height band and
an HTML view, and prints voxel counts and timings.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from wbmp.errors import InputError

NAME = "map"
HELP = "build (and save) the occupancy map and SDF a problem implies"


def add_arguments(parser) -> None:
    """Register ``map build`` and its options."""
    sub = parser.add_subparsers(dest="map_action", metavar="ACTION")
    b = sub.add_parser("build", help="build the map of a problem")
    b.add_argument("problem", help="problem YAML file")
    b.add_argument("-o", "--output", default="map.npz", help="output .npz (default map.npz)")
    b.add_argument("--pgm", metavar="YAML", help="also write a map_saver PGM + YAML slice")
    b.add_argument(
        "--band",
        nargs=2,
        type=float,
        default=(0.05, 0.45),
        metavar=("Z0", "Z1"),
        help="height band of the PGM slice, m (default 0.05 0.45)",
    )
    b.add_argument("--html", metavar="FILE", help="also write an offline HTML view (wbmp.viz)")
    b.add_argument("--exact", action="store_true", help="voxelise obstacles (sensing.mode exact)")


def _save_html(world, path) -> str:
    try:
        # lazy: the CLI imports every command at start; this loads on use
        from wbmp.viz.scene import scene_html
    except ImportError:
        return "html: skipped (wbmp.viz.scene is not available)"
    Path(path).write_text(scene_html(world), encoding="utf-8")
    return f"html: {path}"


def run(args) -> int:
    """Build the map of ``args.problem`` and write the requested files."""
    if getattr(args, "map_action", None) != "build":
        raise InputError("expected an action: wbmp map build PROBLEM.yaml -o map.npz")
    # lazy: the CLI imports every command at start; the map stack loads on use
    from wbmp.perception.build import build_world

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.perception.mapfile import save_map, source_files

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.perception.rosmap import slice_grid, write_map

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.problem import load_problem

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.robot import load_robot

    problem = load_problem(args.problem)
    if args.exact:
        problem = problem.with_world(
            sensing=type(problem.world.sensing)(mode="exact", views=problem.world.sensing.views)
        )
    world = build_world(problem, load_robot(problem.robot_path))
    t = time.perf_counter()
    out = Path(args.output)
    sources = source_files(problem.world)
    if problem.source is not None:
        sources.append(Path(problem.source))
    save_map(world, out, sources)
    lines = [
        f"map: {out} ({world.grid.shape[0]}x{world.grid.shape[1]}x{world.grid.shape[2]} "
        f"voxels at {world.resolution:g} m, {out.stat().st_size / 1e6:.2f} MB; "
        f"use it as world.map)"
    ]
    if args.pgm:
        y = write_map(
            args.pgm,
            slice_grid(world.grid, tuple(args.band)),
            world.resolution,
            [*world.grid.origin[:2], 0.0],
        )
        lines.append(f"pgm: {y} (z in [{args.band[0]:g}, {args.band[1]:g}] m)")
    if args.html:
        lines.append(_save_html(world, args.html))
    world.timings["write"] = time.perf_counter() - t
    c = world.grid.counts()
    lines.append(
        f"voxels: occupied {c['occupied']}, free {c['free']}, unknown {c['unknown']}"
        f" (unknown counts as {world.unknown_as})"
    )
    lines.append(f"sdf: min {np.min(world.sdf.values):.3f} m, max {np.max(world.sdf.values):.3f} m")
    lines.append("timings: " + ", ".join(f"{k} {v * 1e3:.0f} ms" for k, v in world.timings.items()))
    if not getattr(args, "quiet", False):
        print("\n".join(lines))
    return 0
