"""``wbmp simulate SOLUTION.json``: the execution check of a planned motion.

The robot follows the timed trajectory with a Kanayama posture controller fed
by quantised wheel-encoder odometry with seeded slip and command noise
(:mod:`wbmp.planning.execute.tracking`); prints the tracking errors and exits 1 when a
tolerance is broken.
"""

from __future__ import annotations

import json
import types
from pathlib import Path

NAME = "simulate"
HELP = "simulate executing a solution (encoder odometry + tracking controller)"


def add_arguments(parser) -> None:
    parser.add_argument("solution", type=Path, help="solution JSON written by wbmp solve")
    parser.add_argument(
        "--slip",
        type=float,
        default=None,
        help="common-mode wheel slip std (fraction, default 0.01)",
    )
    parser.add_argument(
        "--wheel-noise",
        type=float,
        default=None,
        help="wheel-speed command noise std (fraction, default 0.02)",
    )
    parser.add_argument(
        "--bias",
        type=float,
        default=None,
        help="per-wheel odometry scale error std (fraction, default 0)",
    )
    parser.add_argument("--seed", type=int, default=0, help="noise seed")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")


def _noise(args):
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.planning.execute.tracking import NoiseModel

    kw = {}
    if args.slip is not None:
        kw["slip_std"] = args.slip
    if args.wheel_noise is not None:
        kw["cmd_noise_std"] = args.wheel_noise
    if args.bias is not None:
        kw["bias_std"] = args.bias
    return NoiseModel(**kw)


def run(args) -> int:
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.errors import InputError

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.planning.execute.tracking import simulate_execution

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.robot import load_robot

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.solution import Solution

    sol = Solution.load(args.solution)
    if not sol.success or len(sol.trajectory) < 2:
        raise InputError(f"solution has no motion (status {sol.status})", file=args.solution)
    robot = load_robot()
    timed = types.SimpleNamespace(ok=True, status="solved", t=sol.trajectory.t, q=sol.trajectory.q)
    rep = simulate_execution(timed, robot, noise=_noise(args), seed=args.seed)
    out = {
        "ok": rep.ok,
        "message": rep.message,
        "max_base_error_m": rep.max_base_error_m,
        "rms_base_error_m": rep.rms_base_error_m,
        "final_tool_error_m": rep.final_tool_error_m,
        "max_odometry_drift_m": rep.max_odometry_drift_m,
    }
    if args.json:
        print(json.dumps(out, indent=2))
    elif not getattr(args, "quiet", False):
        for k, v in out.items():
            print(f"{k:22s} {v:.4f}" if isinstance(v, float) else f"{k:22s} {v}")
    return 0 if rep.ok else 1
