"""``wbmp solve PROBLEM.yaml``: plan a reaching motion and write the solution.

Progress goes to stderr; the result table to stdout (to stderr with ``--json``,
which keeps stdout for the JSON document alone). Exit codes (docs/design.md §4):
0 solved, 1 no solution found (the status says why), 2 bad input.

Several problems (or ``-o`` naming a folder: an existing one or ending in ``/``)
make a batch, see :mod:`wbmp.commands._solve_batch`.
"""

from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table

from wbmp.errors import InputError
from wbmp.problem import load_problem
from wbmp.solution import Solution, Status

NAME = "solve"
HELP = "plan a whole-body reaching motion for a problem YAML file"


def add_arguments(parser) -> None:
    """Register the options of ``wbmp solve``."""
    parser.add_argument(
        "problem",
        nargs="+",
        metavar="PROBLEM",
        help="problem YAML file(s) (docs/design.md §3); several: a batch, -o names a folder",
    )
    parser.add_argument(
        "-o", "--output", help="write the solution JSON here (a batch: into this folder)"
    )
    parser.add_argument("--csv", type=Path, help="write the sampled trajectory as CSV here")
    parser.add_argument("--html", type=Path, help="write a self-contained meshcat HTML view")
    parser.add_argument("--view", action="store_true", help="open the live meshcat viewer")
    parser.add_argument(
        "--json", action="store_true", help="print the solution JSON on stdout (only that)"
    )
    parser.add_argument("--time-limit", type=float, help="override options.time_limit (s)")
    parser.add_argument("--seed", type=int, help="override options.seed")
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.executor import add_executor_arguments

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.commands._bag import add_bag_arguments

    add_bag_arguments(parser)
    add_executor_arguments(parser.add_argument_group("batch (several problems)"))


def run(args) -> int:
    """Load, plan, write outputs and report; returns the exit code."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.commands._bag import check_bag_arguments

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.commands._solve_batch import is_batch, run_batch

    check_bag_arguments(args, batch=is_batch(args))
    if is_batch(args):
        return run_batch(args)
    args.problem = args.problem[0]
    quiet = getattr(args, "quiet", False)
    problem = load_or_report(args)
    if problem is None:
        return 2
    plan = _planner()
    if plan is None:
        print("wbmp: error: the planner (wbmp.planning.plan) is not available", file=sys.stderr)
        return 1
    t0 = time.perf_counter()
    with StageProgress(enabled=not quiet) as progress:
        solution = plan(problem, progress=progress)
    wall = time.perf_counter() - t0
    for warning in solution.warnings:  # e.g. a true obstacle the map missed
        print(f"wbmp: warning: {warning}", file=sys.stderr)
    code = 0 if solution.success else 1
    written = _write_outputs(args, solution)
    if args.json:
        sys.stdout.write(solution.to_json() + "\n")
    if not quiet:
        Console(stderr=args.json, highlight=False).print(result_table(solution, wall, written))
    if args.html and not _save_html(solution, args.html):
        code = code or 1
    if args.view and not _serve(solution):
        code = code or 1
    return code


def load_or_report(args):
    """The problem of ``args`` (with its option overrides), or None after reporting bad input.

    Bad input is one line on stderr (``wbmp: error: FILE: FIELD: …``) and, with ``-o`` /
    ``--json``, a solution whose status is ``invalid_problem``; ``--debug`` re-raises.
    """
    try:
        return _load(args)
    except InputError as exc:
        if getattr(args, "debug", False):
            raise
        _write_invalid(args, exc)
        print(f"wbmp: error: {exc}", file=sys.stderr)
        return None


def _load(args):
    problem = load_problem(args.problem)
    changes = {}
    if args.time_limit is not None:
        changes["time_limit"] = args.time_limit
    if args.seed is not None:
        changes["seed"] = args.seed
    if changes:
        try:
            problem = problem.with_options(**changes)
        except InputError as exc:
            flag = "--" + exc.field.replace("_", "-") if exc.field else "option"
            raise InputError(exc.message, field=flag) from None
    return problem


def _planner():
    """``wbmp.planning.plan`` looked up at call time, or None when it does not exist."""
    try:
        module = importlib.import_module("wbmp.planning")
    except ImportError:
        return None
    return getattr(module, "plan", None)


def _write_invalid(args, exc: InputError) -> None:
    """With ``-o`` / ``--json``, still emit a solution whose status is ``invalid_problem``."""
    if not (args.output or args.json):
        return
    name = Path(str(args.problem)).stem or "problem"
    solution = Solution.failure(name, Status.INVALID_PROBLEM, str(exc))
    if args.output:
        try:
            solution.save(args.output)
        except OSError:
            pass
    if args.json:
        sys.stdout.write(solution.to_json() + "\n")


def _write_outputs(args, solution) -> list[str]:
    written = []
    if args.output:
        solution.save(args.output)
        written.append(str(args.output))
    if args.csv:
        solution.to_csv(args.csv)
        written.append(str(args.csv))
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.commands._bag import write_bag

    written += [p for p in [write_bag(args, solution.trajectory, solution.success)] if p]
    return written


def _viz(name: str):
    try:
        module = importlib.import_module("wbmp.viz")
    except ImportError:
        return None
    return getattr(module, name, None)


def _save_html(solution, path) -> bool:
    save_html = _viz("save_html")
    if save_html is None:
        print(
            "wbmp: error: --html needs wbmp.viz.save_html, which is not available", file=sys.stderr
        )
        return False
    save_html(solution, getattr(solution, "world", None), path)
    return True


def _serve(solution) -> bool:
    serve = _viz("serve")
    if serve is None:
        print("wbmp: error: --view needs wbmp.viz.serve, which is not available", file=sys.stderr)
        return False
    serve(solution, getattr(solution, "world", None))
    return True


def _fmt(value, unit: str, scale: float = 1.0, digits: int = 3) -> str:
    if value is None:
        return "—"
    return f"{value * scale:.{digits}g} {unit}"


def result_table(solution, wall_s: float | None = None, written=()) -> Table:
    """A short rich table: status, motion time, planning time by stage, tool error, clearance."""
    style = "green" if solution.success else "red"
    table = Table(title=f"wbmp solve: {solution.problem}", show_header=False, title_justify="left")
    table.add_column("what", style="bold")
    table.add_column("value")
    table.add_row("status", f"[{style}]{solution.status}[/{style}]")
    if solution.message:
        table.add_row("message", solution.message)
    m, ee, tim = solution.metrics, solution.end_effector, solution.timing_s.to_dict()
    table.add_row("motion time", _fmt(m.motion_time_s, "s"))
    start = {k: tim.pop(k) for k in ("process_start", "process_start_cpu") if k in tim}
    stages = ", ".join(f"{k} {v:.2f}" for k, v in tim.items() if k != "total" and v)
    total = tim.get("total") or wall_s
    table.add_row("planning time", _fmt(total, "s") + (f"  ({stages})" if stages else ""))
    if start:  # the first plan of the process: its start-up (imports) before planning
        wall = f"{start['process_start']:.2f} s, " if "process_start" in start else ""
        cpu = start.get("process_start_cpu", 0.0)
        table.add_row("process start-up", f"{wall}{cpu:.2f} s CPU (imports; before planning)")
    table.add_row("tool position error", _fmt(ee.position_error_m, "mm", 1e3))
    table.add_row("tool orientation error", _fmt(ee.orientation_error_rad, "rad"))
    table.add_row("min clearance", _fmt(m.min_clearance_m, "mm", 1e3))
    for warning in solution.warnings:
        table.add_row("[yellow]warning[/yellow]", warning)
    for path in written:
        table.add_row("wrote", path)
    return table


class StageProgress:
    """The ``progress(stage, fraction, info)`` callback of ``plan``, drawn with rich on stderr.

    On a terminal each stage gets a bar (a pulsing one while ``fraction`` is None);
    otherwise one line per new stage is written.
    """

    def __init__(self, enabled: bool = True):
        self.enabled = enabled
        self.console = Console(stderr=True, highlight=False)
        self._progress = None
        self._task = None
        self._stage = None

    def __enter__(self):
        if self.enabled and self.console.is_terminal:
            # lazy: rich loads only for terminal output
            from rich.progress import (
                BarColumn,
                Progress,
                SpinnerColumn,
                TextColumn,
                TimeElapsedColumn,
            )

            self._progress = Progress(
                SpinnerColumn(),
                TextColumn("{task.fields[stage]:<18}"),
                BarColumn(),
                TextColumn("{task.fields[info]}"),
                TimeElapsedColumn(),
                console=self.console,
                transient=False,
            )
            self._progress.start()
        return self

    def __exit__(self, *exc):
        if self._progress is not None:
            self._finish_task()
            self._progress.stop()
        return False

    def _finish_task(self):
        if self._task is not None:
            self._progress.update(self._task, total=1, completed=1)

    def __call__(self, stage: str, fraction: float | None = None, info: str = "") -> None:
        if not self.enabled:
            return
        if self._progress is None:
            if stage != self._stage:
                self.console.print(f"[{stage}] {info}".rstrip())
            self._stage = stage
            return
        if stage != self._stage:
            self._finish_task()
            self._task = self._progress.add_task("", total=None, stage=stage, info=info)
            self._stage = stage
        total = None if fraction is None else 1.0
        completed = 0.0 if fraction is None else min(max(float(fraction), 0.0), 1.0)
        self._progress.update(self._task, total=total, completed=completed, info=info)
