"""``wbmp model``: inspect the robot model and (re)generate the model files.

``wbmp model info [--robot NAME|YAML]`` prints the degrees of freedom, the joint
limits (deg and rad), the link lengths of Table 2.1, the arm's reach and the
sensors. ``wbmp model build [-o DIR] [--check]`` writes ``robuter_ulm.urdf`` and
``robuter_ulm.yaml`` (default: the repository's ``models/``); with ``--check``
it writes nothing and exits 1 when the files in DIR differ from freshly
generated ones. ``wbmp model build --solver-cache [--robot NAME|YAML]`` compiles the
trajectory optimiser for the model into the user cache (``$WBMP_CACHE_DIR``, else the
platform's user cache dir) so that the first plan does not wait for it;
``--clear-cache`` deletes that cache.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

NAME = "model"
HELP = "show the robot model (info) or regenerate the URDF/model YAML (build)"

#: joint names of Table 2.1 with the MDH symbol of each non-zero length.
_LENGTH_SYMBOLS = ("d1", "d2", "d3", "d4", "deff")


def add_arguments(parser) -> None:
    """Add the ``info`` and ``build`` sub-commands."""
    sub = parser.add_subparsers(dest="model_command", metavar="{info,build}")
    info = sub.add_parser("info", help="DoF, joint limits, link lengths, reach, sensors")
    info.add_argument(
        "--robot", default="robuter_ulm", help="model name under models/ or a model YAML path"
    )
    info.add_argument(
        "--samples", type=int, default=20000, help="random configurations for the reach"
    )
    info.add_argument("--seed", type=int, default=0, help="seed of the reach sampling")
    build = sub.add_parser("build", help="write models/robuter_ulm.{urdf,yaml}")
    build.add_argument("-o", "--output", type=Path, default=None, help="output folder")
    build.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 when the files in the folder are stale",
    )
    build.add_argument(
        "--solver-cache",
        action="store_true",
        help="compile the trajectory optimiser into the user cache (once per model)",
    )
    build.add_argument(
        "--clear-cache", action="store_true", help="delete the user cache of compiled solvers"
    )
    build.add_argument(
        "--robot", default="robuter_ulm", help="with --solver-cache: model name or YAML path"
    )
    parser.set_defaults(_model_parser=parser)


def run(args) -> int:
    """Dispatch to ``info`` or ``build``; print help (exit 2) without a sub-command."""
    cmd = getattr(args, "model_command", None)
    if cmd == "info":
        return _info(args)
    if cmd == "build":
        return _build(args)
    args._model_parser.print_help()
    return 2


# ----------------------------------------------------------------- build
def _build(args) -> int:
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.paths import models_dir

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.robot import model_gen

    if args.clear_cache or args.solver_cache:
        return _solver_cache(args)
    folder = Path(args.output) if args.output is not None else models_dir()
    if args.check:
        stale = model_gen.stale_models(folder)
        if stale:
            for p in stale:
                what = "missing" if not p.exists() else "differs from the generator"
                print(f"stale: {p} ({what})")
            print("run `wbmp model build` to regenerate")
            return 1
        print(f"up to date: {folder}")
        return 0
    for p in model_gen.write_models(folder):
        print(f"wrote {p}")
    return 0


def _solver_cache(args) -> int:
    """``--clear-cache`` and/or ``--solver-cache``: delete, then (re)build the compiled pieces."""

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp import cache

    if args.clear_cache:
        print(f"removed {cache.clear()}")
    if not args.solver_cache:
        return 0
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.planning.optimise.nlp import SlotLayout, compiled_nlp

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.robot import load_robot

    t0 = time.perf_counter()
    nlp = compiled_nlp(load_robot(args.robot), 3, SlotLayout())
    if not nlp.is_compiled:
        print("no C compiler: the optimiser will run in CasADi's virtual machine")
        return 1
    print(f"trajectory optimiser ready in {cache.cache_dir()} ({time.perf_counter() - t0:.1f} s)")
    return 0


# ------------------------------------------------------------------ info
def link_lengths() -> list[tuple[str, float]]:
    """Non-zero MDH lengths of Table 2.1 as ``(symbol, metres)``, in table order."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.robot import thesis

    out, k = [], 0
    for _alpha, d, _theta, a in thesis.MDH_ROWS:
        if d:
            out.append((_LENGTH_SYMBOLS[k], d / 1000.0))
            k += 1
        if a:
            out.append(("a3", a / 1000.0))
    return out


def arm_reach(robot, samples: int = 20000, seed: int = 0) -> float:
    """Largest distance (m) from the shoulder (``ulm_link2`` origin) to the tool point.

    Sampled over the arm's joint limits with a seeded generator; base fixed at 0.
    """
    rng = np.random.default_rng(seed)
    q = np.zeros(robot.nq)
    best = 0.0
    for arm in rng.uniform(robot.lower[3:], robot.upper[3:], (samples, 6)):
        q[3:] = arm
        shoulder = robot.fk(q, "ulm_link2")[:3, 3]
        best = max(best, float(np.linalg.norm(robot.tool_pose(q)[:3, 3] - shoulder)))
    return best


def _info(args) -> int:
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.robot import load_robot

    robot = load_robot(args.robot)
    spec = robot.spec
    print(f"robot: {robot.name}  ({robot.urdf_path})")
    print(f"DoF: {robot.nq}  (base 3: x, y, theta; arm 6)")
    print("joints:")
    print(f"  {'name':<11} {'lower':>9} {'upper':>9}   {'lower':>9} {'upper':>9}")
    print(f"  {'':<11} {'(deg)':>9} {'(deg)':>9}   {'(rad)':>9} {'(rad)':>9}")
    for i, name in enumerate(robot.joint_names):
        lo, hi = robot.lower[i], robot.upper[i]
        if name in ("base_x", "base_y"):
            print(f"  {name:<11} {'-':>9} {'-':>9}   {'-inf':>9} {'+inf':>9}   (m)")
            continue
        if not np.isfinite(lo):
            print(f"  {name:<11} {'-':>9} {'-':>9}   {'-inf':>9} {'+inf':>9}")
            continue
        print(f"  {name:<11} {math.degrees(lo):9.1f} {math.degrees(hi):9.1f}   {lo:9.4f} {hi:9.4f}")
    print("link lengths (Table 2.1, MDH):")
    print("  " + ", ".join(f"{s} = {v:.5g} m" for s, v in link_lengths()))
    mx, my, mz = spec["arm"]["mount_xyz"]
    print(f"arm mount (ulm_base in base_link): ({mx}, {my}, {mz}) m")
    reach = arm_reach(robot, args.samples, args.seed)
    print(
        f"reach: {reach:.3f} m  (max tool distance from the shoulder, "
        f"{args.samples} samples, seed {args.seed})"
    )
    lo, hi = robot.base_box
    print(
        f"base box: x [{lo[0]}, {hi[0]}], y [{lo[1]}, {hi[1]}], z [{lo[2]}, {hi[2]}] m; "
        f"wheel radius {robot.wheel_radius} m, half-track {robot.half_track} m"
    )
    print(f"collision spheres: {len(robot.sphere_radii)}")
    k, kin = spec["kinect"], robot.kinect
    print(
        f"kinect: frame {k['frame']}, mount ({', '.join(str(v) for v in k['mount_xyz'])}) m "
        f"in base_link, pitched {k['mount_pitch_deg']} deg down"
    )
    print(
        f"  {kin.width}x{kin.height} px, fx {kin.fx}, fy {kin.fy}, cx {kin.cx}, cy {kin.cy}; "
        f"range {kin.min_range}-{kin.max_range} m"
    )
    print(f"sonars: {len(robot.sonars)} (Table 3.3, in base_link)")
    print(f"  {'id':>3} {'x (m)':>8} {'y (m)':>8} {'z (m)':>7} {'yaw (deg)':>9}")
    for s, (x, y, z, yaw) in zip(spec["sonars"], robot.sonars, strict=True):
        print(f"  {s['id']:>3} {x:8.4f} {y:8.4f} {z:7.4f} {math.degrees(yaw):9.1f}")
    return 0
