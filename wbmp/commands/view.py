"""``wbmp view SOLUTION.json [--problem PROBLEM.yaml] [--html out.html] [--png out.png]``.

Rebuilds the world of the problem (``--problem``, else the solution's optional
``problem_file`` field, relative to the solution file) and shows the planned
motion: written as offline HTML (``--html``), rendered to PNG with headless
chromium (``--png``), or, with neither, served live on 127.0.0.1 until Ctrl-C.
"""

from __future__ import annotations

import json
import logging
import tempfile
from pathlib import Path

from wbmp.errors import InputError

NAME = "view"
HELP = "show a solution with its map in meshcat (live on 127.0.0.1, or --html / --png)"

log = logging.getLogger("wbmp")


def add_arguments(parser) -> None:
    """Register the options of ``wbmp view``."""
    parser.add_argument("solution", type=Path, help="solution JSON written by wbmp solve")
    parser.add_argument("--problem", type=Path, help="problem YAML (default: its problem_file)")
    parser.add_argument("--html", type=Path, help="write a self-contained HTML view here")
    parser.add_argument("--png", type=Path, help="write a screenshot (needs chromium)")
    parser.add_argument("--port", type=int, help="HTTP port of the live viewer (default 7000+)")


def load_solution(path: Path):
    """(Solution, problem_file or None) from a solution JSON; InputError when invalid."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.solution import Solution

    try:
        data = json.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the solution file: {exc}", file=path) from None
    except json.JSONDecodeError as exc:
        raise InputError(f"not a JSON document: {exc}", file=path) from None
    if not isinstance(data, dict):
        raise InputError("expected a JSON object", file=path)
    problem_file = data.pop("problem_file", None)
    try:
        solution = Solution.from_dict(data)
    except InputError as exc:
        raise InputError(exc.message, file=path, field=exc.field) from None
    except (KeyError, TypeError) as exc:
        raise InputError(f"not a wbmp solution: missing {exc}", file=path) from None
    return solution, problem_file


def _problem_path(args, problem_file) -> Path | None:
    if args.problem is not None:
        return args.problem
    if not problem_file:
        return None
    p = Path(problem_file)
    if not p.is_absolute():
        beside = args.solution.resolve().parent / p
        p = beside if beside.exists() or not p.exists() else p
    return p


def run(args) -> int:
    """Load, rebuild the world, then write HTML / PNG or serve; returns the exit code."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.robot import load_robot

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.viz import save_html, screenshot_html, serve

    solution, problem_file = load_solution(args.solution)
    problem_path = _problem_path(args, problem_file)
    world, robot = None, None
    if problem_path is not None:
        # lazy: the CLI imports every command at start; this loads on use
        from wbmp.perception import build_world

        # lazy: the CLI imports every command at start; this loads on use
        from wbmp.problem import load_problem

        problem = load_problem(problem_path)
        robot = load_robot(problem.robot)
        world = build_world(problem, robot)
    else:
        log.warning("no --problem and no problem_file in the solution: showing the motion only")
        robot = load_robot()

    if args.html is None and args.png is None:
        serve(solution, world, robot, port=args.port)
        return 0
    with tempfile.TemporaryDirectory(prefix="wbmp-view-") as tmp:
        html = args.html if args.html is not None else Path(tmp) / "view.html"
        save_html(solution, world, html, robot=robot)
        if args.html is not None:
            print(f"html: {args.html} ({args.html.stat().st_size / 1e6:.1f} MB)")
        if args.png is not None:
            screenshot_html(html, args.png)
            print(f"png: {args.png}")
    return 0
