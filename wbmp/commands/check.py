"""``wbmp check PROBLEM.yaml``: validate a problem file and summarise it.

Exit code 0 when the file is valid, 2 (one line on stderr, from :mod:`wbmp.cli`)
when it is not.
"""

from __future__ import annotations

from wbmp.problem import load_problem

NAME = "check"
HELP = "validate a problem YAML file and print a summary of robot, world and goal"


def add_arguments(parser) -> None:
    """Register the positional ``problem`` argument."""
    parser.add_argument("problem", help="problem YAML file (docs/design.md §3)")


def run(args) -> int:
    """Load and validate ``args.problem``; print its summary unless ``--quiet``."""
    problem = load_problem(args.problem)
    if not getattr(args, "quiet", False):
        print(problem.summary())
        print(f"ok: {args.problem} is a valid problem")
    return 0
