"""``wbmp run PROBLEM.yaml -o run.json``: plan, then execute in simulation while the scene
changes (docs/design.md §3.2, §4.1), replanning from the robot's own Kinect frames.

Exit codes as ``wbmp solve``: 0 the goal was reached, 1 not (the status says why),
2 bad input.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from wbmp.commands.solve import StageProgress, load_or_report

NAME = "run"
HELP = "plan and execute a problem in simulation while its scene changes (world.events)"


def add_arguments(parser) -> None:
    """Register the options of ``wbmp run``."""
    parser.add_argument("problem", help="problem YAML file (docs/design.md §3, with world.events)")
    parser.add_argument("-o", "--output", type=Path, help="write run.json here")
    parser.add_argument(
        "--html",
        type=Path,
        help="write the run page: the run animated, with the map, unseen space, sonar echoes, "
        "replans and any contact (docs/run-page.md)",
    )
    parser.add_argument("--json", action="store_true", help="print run.json on stdout (only that)")
    parser.add_argument("--time-limit", type=float, help="override options.time_limit (s)")
    parser.add_argument("--seed", type=int, help="override options.seed")
    parser.add_argument(
        "--look",
        action="store_true",
        help="the next stretch enters only observed space: unseen space it would enter is "
        "presumed occupied and the run replans round it (docs/sensing.md)",
    )
    parser.add_argument(
        "--take-over",
        action="store_true",
        help="a replan whose handover drives on starts the new motion from the moving state, "
        "no stop (it stops and plans from rest when that fails; docs/take-over.md)",
    )
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.commands._bag import add_bag_arguments

    add_bag_arguments(parser)


def run(args) -> int:
    """Load, run, write outputs and report; returns the exit code."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.commands._bag import check_bag_arguments, write_bag

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.run import run as run_problem

    check_bag_arguments(args)
    quiet = getattr(args, "quiet", False)
    problem = load_or_report(args)
    if problem is None:
        return 2
    t0 = time.perf_counter()
    with StageProgress(enabled=not quiet) as progress:
        result = run_problem(problem, progress=progress, look=args.look, take_over=args.take_over)
    wall = time.perf_counter() - t0
    for warning in result.warnings:  # a contact with the true scene
        print(f"wbmp: warning: {warning}", file=sys.stderr)
    text = result.to_json()
    if args.output:
        Path(args.output).write_text(text)
    write_bag(args, result.trajectory)
    if args.html:
        # lazy: the CLI imports every command at start; this loads on use
        from wbmp.viz.run_anim import save_run_html

        save_run_html(result, args.html)
    if args.json:
        sys.stdout.write(text + "\n")
    elif not quiet:
        out = sys.stdout
        print(f"run {problem.name}: {result.status} {result.message}".rstrip(), file=out)
        for r in json.loads(text)["replans"]:
            print(
                f"  replan at t = {r['t']:.2f} s ({r['trigger']}): {r['status']}, "
                f"latency {r['latency_s']:.2f} s, braking {r['brake_time_s']:.2f} s",
                file=out,
            )
        print(
            f"  motion {result.trajectory.duration:.2f} s, closest to the true scene "
            f"{result.min_true_clearance:.3f} m, wall time {wall:.1f} s",
            file=out,
        )
    return 0 if result.success else 1
