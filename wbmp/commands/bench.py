"""``wbmp bench``: benchmarks and benchmark problems.

Modes (one function each):

* ``wbmp bench --mapping``: occupancy integration and SDF rebuild timings;
* ``wbmp bench generate --rooms N --seed S -o DIR``: write N procedurally generated
  reaching problems (:mod:`wbmp.bench.generate`), feasible by construction;
  with ``--map MAP.yaml`` (repeatable) N problems per real ROS map instead
  (:mod:`wbmp.bench.generate_map`);
* ``wbmp bench generate --dynamic --rooms N --seed S -o DIR``: generated problems whose
  scene changes while the robot drives, and ``wbmp bench --dynamic [PATHS…]``: run them
  with ``wbmp run`` (:mod:`wbmp.bench.dynamic`);
* ``wbmp bench --fresh N --seed S [--dynamic] [--family F]``: draw a test split now
  (problems witnessed by any planner, a seed never used for tuning) and benchmark it
  next to the dev split (:mod:`wbmp.bench.fresh`, ``docs/benchmarks-method.md``);
* ``wbmp bench [PATHS…] [--planners wbmp,ompl,sequential] [--repeat K] [--workers W]
  [-o results.json] [--csv results.csv] [--scaling]``: the planner benchmark
  (:mod:`wbmp.bench.cli_run`, :mod:`wbmp.bench.runner`);
* ``--report DIR`` (planner or dynamic benchmark) and ``wbmp bench report R.json [R2.json…]
  -o DIR``: a page with plots from the results (:mod:`wbmp.bench.plots`).
"""

from __future__ import annotations

import json
from pathlib import Path

from wbmp.errors import InputError

NAME = "bench"
HELP = (
    "planner benchmark (PATHS, --planners, --scaling), --mapping, "
    "benchmark problems (generate --rooms N --seed S -o DIR), "
    "and a test split drawn now (--fresh N --seed S)"
)


def add_arguments(parser) -> None:
    """Register the mode selection and the options of every mode."""
    parser.add_argument(
        "targets",
        nargs="*",
        metavar="MODE|PATHS",
        help="'generate' to write generated problems, else problem files or folders to benchmark",
    )
    parser.add_argument("--mapping", action="store_true", help="mapping benchmark")
    parser.add_argument(
        "--dynamic",
        action="store_true",
        help="scene-change benchmark (wbmp run); with 'generate': write dynamic problems",
    )
    parser.add_argument(
        "--look",
        action="store_true",
        help="with --dynamic: runs with the look-ahead rule (wbmp run --look)",
    )
    parser.add_argument(
        "--take-over",
        action="store_true",
        help="with --dynamic: replans take over at speed (wbmp run --take-over)",
    )
    parser.add_argument(
        "--report", metavar="DIR", help="also write DIR/report.md with PNG plots of the results"
    )
    parser.add_argument("--repeats", type=int, default=7, help="repeats per figure (median)")
    g = parser.add_argument_group("generate")
    g.add_argument("--rooms", type=int, default=30, help="number of problems (default 30)")
    g.add_argument(
        "--seed", type=int, default=None, help="generator seed (default 1; --fresh: required)"
    )
    g.add_argument(
        "--map",
        action="append",
        metavar="MAP.yaml",
        help="generate reaching problems on this ROS map instead of rooms (repeatable; "
        "--rooms problems per map)",
    )
    g.add_argument(
        "-o",
        "--output",
        default=None,
        help="generate: output directory (default problems/bench); run: results JSON",
    )
    f = parser.add_argument_group("test split drawn now (--fresh)")
    f.add_argument(
        "--fresh",
        type=int,
        default=None,
        metavar="N",
        help="draw N witnessed problems for --seed (a seed never used for tuning) and "
        "benchmark them next to the dev split",
    )
    f.add_argument(
        "--family",
        default=None,
        help="draw from this family only (an unknown name lists them; docs/benchmarks-method.md)",
    )
    f.add_argument(
        "--fresh-dir", default=None, help="folder of the drawn split (default: a temp folder)"
    )
    f.add_argument(
        "--witness",
        default="wbmp,ompl,ompl_rs,sequential",
        help="planners asked for a witness, in order (default all)",
    )
    f.add_argument(
        "--dev-results",
        default=None,
        metavar="JSON",
        help="the dev split's results (wbmp bench [--dynamic] -o JSON) instead of running it",
    )
    f.add_argument("--no-dev", action="store_true", help="do not run the dev split")
    f.add_argument(
        "--allow-dev-seed", action="store_true", help="draw with a dev seed all the same"
    )
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.cli_run import add_run_arguments

    add_run_arguments(
        parser.add_argument_group("planner benchmark"), positional=False, output=False
    )


def run(args) -> int:
    """Dispatch to the selected mode."""
    targets = list(getattr(args, "targets", None) or [])
    if args.mapping:
        return run_mapping(args)
    if getattr(args, "fresh", None) is not None:
        # lazy: the CLI imports every command at start; this loads on use
        from wbmp.commands._bench_fresh import run_fresh

        if getattr(args, "report", None) and not args.output:  # the report reads the JSON
            args.output = str(_mkdir(args.report) / "results.json")
        rc = run_fresh(args, targets)
        return run_report([args.output], args.report) if getattr(args, "report", None) else rc
    if args.seed is None:
        args.seed = 1
    if targets and targets[0] == "generate":
        if len(targets) > 1:
            raise InputError(f"unexpected arguments after 'generate': {' '.join(targets[1:])}")
        return run_generate(args)
    if targets and targets[0] == "report":
        return run_report(targets[1:], args.output or getattr(args, "report", None))
    if getattr(args, "report", None) and not args.output:  # the report needs the results JSON
        args.output = str(_mkdir(args.report) / "results.json")
    if getattr(args, "dynamic", False):
        rc = run_dynamic(args, targets)
    else:
        # lazy: the CLI imports every command at start; this loads on use
        from wbmp.bench.cli_run import run_from_args

        args.paths = targets
        rc = run_from_args(args)
    return run_report([args.output], args.report) if getattr(args, "report", None) else rc


def _mkdir(path):
    Path(path).mkdir(parents=True, exist_ok=True)
    return Path(path)


def run_report(results, out_dir) -> int:
    """``wbmp bench report R.json [R2.json…] -o DIR``: the report page and plots."""
    if not results or not out_dir:
        raise InputError("expected results JSON files and -o DIR", field="report")
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.plots import write_report

    print(f"report: {write_report(results, out_dir)}")
    return 0


def run_mapping(args) -> int:
    """Mapping benchmark: render, integrate and SDF timings."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.mapping import run_mapping_benchmark

    r = run_mapping_benchmark(repeats=max(1, args.repeats))
    print(
        f"mapping ({r['voxels']} voxels, {r['valid_pixels']} valid pixels, "
        f"{r['primitives']} primitives):\n"
        f"  render frame    {r['render_ms']:7.1f} ms\n"
        f"  integrate frame {r['integrate_ms']:7.1f} ms (goal <= {r['integrate_goal_ms']:.0f})\n"
        f"  rebuild SDF     {r['sdf_ms']:7.1f} ms (goal <= {r['sdf_goal_ms']:.0f})"
    )
    return 0


def run_generate(args) -> int:
    """Write ``--rooms`` generated problems of ``--seed`` to ``--output``."""
    if args.rooms < 1:
        raise InputError(f"expected --rooms >= 1, got {args.rooms}", field="--rooms")
    if args.seed < 0:
        raise InputError(f"expected --seed >= 0, got {args.seed}", field="--seed")
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.generate import generate_problems, write_problems

    if getattr(args, "map", None):
        return run_generate_maps(args)
    if getattr(args, "dynamic", False):
        # lazy: the CLI imports every command at start; this loads on use
        from wbmp.bench.dynamic import generate_dynamic_problems

        def tell(k, n, name):
            print(f"  {k}/{n} {name}", flush=True)

        problems = generate_dynamic_problems(args.rooms, args.seed, progress=tell)
        out = args.output or "problems/bench_dynamic"
        paths = write_problems(problems, out)
        print(f"wrote {len(paths)} dynamic problems to {out}")
        return 0
    problems = generate_problems(args.rooms, args.seed)
    out = args.output or "problems/bench"
    paths = write_problems(problems, out)
    kinds = {}
    for gp in problems:
        key = (gp.kind, gp.data["world"]["sensing"]["mode"])
        kinds[key] = kinds.get(key, 0) + 1
    summary = ", ".join(f"{n} {k} ({m})" for (k, m), n in sorted(kinds.items()))
    print(f"wrote {len(paths)} problems to {out}: {summary}")
    return 0


def run_dynamic(args, targets) -> int:
    """``wbmp bench --dynamic [PATHS]``: run problems with scene events and report."""

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.dynamic import run_dynamic_bench, summary_text

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.paths import problems_dir

    paths = targets or [str(problems_dir() / "bench_dynamic")]

    def tell(rec):
        if not getattr(args, "no_progress", False):
            print(
                f"  {rec['problem']}: {rec['status']}, {len(rec['replans'])} replans, "
                f"closest {rec['min_true_clearance_m']:.3f} m, {rec['wall_s']:.1f} s",
                flush=True,
            )

    workers = max(1, int(args.workers))
    res = run_dynamic_bench(
        paths, workers=workers, progress=tell, look=args.look, take_over=args.take_over
    )
    print(summary_text(res["summary"]))
    if args.output:
        with open(args.output, "w") as fh:
            json.dump(res, fh, indent=1, default=float)
    return 0


def run_generate_maps(args) -> int:
    """Write ``--rooms`` problems on each ``--map`` to ``--output``."""

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.generate import write_problems

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.generate_map import generate_map_problems, index_map

    out = args.output or "problems/bench_real"
    total = 0
    for m in args.map:
        if not Path(m).is_file():
            raise InputError("no such ROS map YAML", file=m, field="--map")
        site = index_map(m)
        problems = generate_map_problems(m, args.rooms, args.seed, out, site)
        write_problems(problems, out)
        total += len(problems)
        routes = ", ".join(f"{gp.info['route_m']:.1f}" for gp in problems)
        print(f"{m}: {len(problems)} problems (routes {routes} m)")
    print(f"wrote {total} problems to {out}")
    return 0
