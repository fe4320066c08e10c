"""``wbmp verify PROBLEM.yaml SOLUTION.json``: the judge's verdict on any motion
(docs/design.md §4.2).

The document is a solution (§4: from ``wbmp solve``, a baseline or another
planner) or a run (§4.1: ``wbmp run -o run.json``). Exit codes: 0 every check
passes; 1 a violation (one line each on stdout: what, when, which part, by how
much); 2 bad input (one line on stderr naming the file and the field).
``--json`` prints the verdict as one JSON document instead.
"""

from __future__ import annotations

import json
from pathlib import Path

from wbmp.errors import InputError

NAME = "verify"
HELP = "judge a solution or run JSON against its problem (independent of the planner)"


def add_arguments(parser) -> None:
    """Register ``problem``, ``solution`` and ``--json``."""
    parser.add_argument("problem", help="problem YAML file (docs/design.md §3)")
    parser.add_argument("solution", help="solution or run JSON file (docs/design.md §4, §4.1)")
    parser.add_argument("--json", action="store_true", help="print the verdict as JSON")


def read_document(path) -> dict:
    """The parsed JSON of ``path``; :class:`InputError` naming it when unreadable."""
    path = Path(path)
    if not path.is_file():
        raise InputError("no such file", file=str(path))
    try:
        return json.loads(path.read_text())
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"not valid JSON ({exc})", file=str(path)) from None


def run(args) -> int:
    """Judge ``args.solution`` for ``args.problem``; the exit code."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.judge import judge

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.problem import load_problem

    problem = load_problem(args.problem)
    doc = read_document(args.solution)
    verdict = judge(problem, doc, file=str(args.solution))
    if args.json:
        # lazy: the CLI imports every command at start; this loads on use
        from wbmp.judge.core import json_safe

        print(json.dumps(json_safe(verdict.to_dict()), indent=2, allow_nan=False))
    else:
        for line in verdict.lines():
            print(line)
        if verdict.ok and not getattr(args, "quiet", False):
            fig = verdict.figures
            print(
                f"ok: {len(verdict.checks)} checks pass on {fig['checked_poses']} poses "
                f"(min clearance {_mm(fig['min_clearance_m'])}, "
                f"self {_mm(fig['min_self_distance_m'])})"
            )
    return 0 if verdict.ok else 1


def _mm(v) -> str:
    return "n/a" if v is None else f"{v * 1000:.1f} mm"
