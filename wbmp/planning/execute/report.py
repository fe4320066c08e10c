"""The execution check of a planned motion, recorded in its Solution's metrics."""

from __future__ import annotations

from types import SimpleNamespace

from wbmp.planning.execute.tracking import simulate_execution


def add_execution_check(sol, robot, seed) -> None:
    """Simulate executing ``sol``'s trajectory (encoder odometry + Kanayama tracking,
    :func:`simulate_execution`) and record it in ``metrics.extra`` (``execution_*``).

    Parameters
    ----------
    sol : wbmp.solution.Solution
        A solved motion (its ``trajectory``: times (N,) s, configurations (N, 9)).
    robot : wbmp.robot.Robot
    seed : int
        Seed of the simulated wheel slip and encoder noise.
    """
    tr = sol.trajectory
    timed = SimpleNamespace(ok=True, status="solved", t=tr.t, q=tr.q)
    rep = simulate_execution(timed, robot, seed=int(seed))
    sol.metrics.extra.update(
        {
            "execution_ok": bool(rep.ok),
            "execution_max_base_error_m": float(rep.max_base_error_m),
            "execution_rms_base_error_m": float(rep.rms_base_error_m),
            "execution_final_tool_error_m": float(rep.final_tool_error_m),
        }
    )
