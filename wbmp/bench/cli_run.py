"""Arguments and run logic of ``wbmp bench [PATHS…]`` (the planner benchmark) and ``--scaling``.

``wbmp bench [PATHS…] [--planners wbmp,ompl,sequential] [--repeat K] [--workers W]
[--executor serial|process|dask] [--scheduler tcp://HOST:PORT]
[-o results.json] [--csv results.csv] [--scaling] [--profile]``; PATHS default to
``problems/bench`` when it exists, else ``problems/``.
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path

from wbmp.bench.executor import add_executor_arguments, options_from_args
from wbmp.bench.report import json_safe, machine_info, package_versions, render_tables
from wbmp.bench.runner import DEFAULT_PLANNERS, run_bench
from wbmp.bench.scaling import render_scaling, run_scaling
from wbmp.errors import InputError
from wbmp.paths import problems_dir
from wbmp.planning import profiling


def add_run_arguments(parser, positional: bool = True, output: bool = True) -> None:
    """Register the planner-benchmark arguments on ``parser``.

    ``positional`` / ``output``: also register ``paths`` and ``-o/--output`` (a
    parser that already has a positional list or ``-o`` sets ``args.paths``
    itself and shares its ``-o``).
    """
    if positional:
        parser.add_argument(
            "paths",
            nargs="*",
            help="problem files or folders (default problems/bench or problems/)",
        )
    parser.add_argument(
        "--planners",
        default=",".join(DEFAULT_PLANNERS),
        help="comma-separated planners (wbmp, ompl, ompl_rs, sequential)",
    )
    parser.add_argument("--repeat", type=int, default=1, help="timed runs per problem and planner")

    add_executor_arguments(parser)
    if output:
        parser.add_argument("-o", "--output", default=None, help="write the results JSON here")
    parser.add_argument(
        "--csv", default=None, help="write one CSV row per (problem, planner, repeat)"
    )
    parser.add_argument(
        "--scaling",
        action="store_true",
        help="scaling runs: growing rooms and clutter, time per stage and memory",
    )
    parser.add_argument("--no-warmup", action="store_true", help="time the first call as well")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument(
        "--profile",
        action="store_true",
        help="print the top functions (cProfile) of each planner stage (use --workers 1)",
    )


def default_paths() -> list:
    """``problems/bench`` when it exists, else ``problems/``."""

    root = Path(problems_dir())
    bench = root / "bench"
    return [bench if bench.is_dir() else root]


def run_from_args(args) -> int:
    """Run the benchmark selected by ``args``; 0 when it ran (whatever the success rates)."""
    # lazy: rich loads only for terminal output
    from rich.console import Console

    if not getattr(args, "debug", False):
        logging.getLogger("wbmp").setLevel(logging.ERROR)
    console = Console(width=None if sys.stdout.isatty() else 200)
    if args.repeat < 1 or args.workers < 1:
        raise InputError("--repeat and --workers must be >= 1")
    if args.scaling:
        rows = run_scaling(progress=not args.no_progress)
        render_scaling(rows, console)
        if args.output:
            doc = {"machine": machine_info(), "versions": package_versions(), "scaling": rows}
            Path(args.output).write_text(json.dumps(json_safe(doc), indent=2))
        return 0

    planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    paths = getattr(args, "paths", None) or default_paths()

    if args.profile:
        profiling.enable()
    res = run_bench(
        paths,
        planners=planners,
        repeat=args.repeat,
        progress=not args.no_progress,
        warmup=not args.no_warmup,
        executor=options_from_args(args),
    )
    if not res.records:
        raise InputError(f"no problem files in {', '.join(map(str, paths))}")
    m = res.machine
    console.print(
        f"{m['cpu_model']} ({m['cpu_count']} cores), Python {m['python']}, "
        f"{res.executor} executor, workers {res.workers}, wall {res.wall_time_s:.1f} s"
    )
    render_tables(res, console)
    if args.profile:
        console.print(
            "cProfile per stage, all planners and repeats together (own time, s):",
            profiling.report(profiling.disable()),
            markup=False,
            highlight=False,
        )
    retried = {r["problem"]: r["retried"] for r in res.records if r.get("retried")}
    if retried:
        console.print(
            "run again after their worker died: "
            + ", ".join(f"{p} ({n}x)" for p, n in retried.items())
        )
    if args.output:
        res.save_json(args.output)
        print(f"results: {args.output}", file=sys.stderr)
    if args.csv:
        res.save_csv(args.csv)
        print(f"rows: {args.csv}", file=sys.stderr)
    return 0
