"""What a request is decided on before any planning: a start or target in collision, a
target out of reach (:func:`early_status`)."""

from __future__ import annotations

import numpy as np

from wbmp.perception.costmap import footprint_clearance
from wbmp.planning.seed.passage import unreachable_reason
from wbmp.solution import Status

#: highest tool point the arm reaches (shoulder 0.73 m + reach 1.03 m), m
MAX_TOOL_HEIGHT = 1.75
#: farthest horizontal distance from the base's footprint centre to a reachable target, m
MAX_HORIZONTAL_REACH = 1.35


def early_status(att):
    """(status, message) for problems decided without planning, else None.

    ``att``: the request's :class:`wbmp.planning.pipeline.Attempt` (its context,
    verifier, start configuration (9,) and goal)."""
    ctx, goal, q_start = att.ctx, att.goal, att.q_start
    robot = ctx.robot
    dm, _, ds = att.verifier.clearances(q_start)  # the map and the robot only
    if dm < -1e-3:
        return Status.START_IN_COLLISION, f"the start configuration collides (map {dm:.3f} m)"
    if ds < -1e-3:
        return Status.START_IN_COLLISION, "the start configuration collides with itself"
    if not robot.within_limits(q_start):
        return Status.START_IN_COLLISION, "the start arm configuration is outside joint limits"
    if goal.position is not None:
        p = np.asarray(goal.position)
        if ctx.sdf.query(p[None])[0] < 0.04:
            return Status.GOAL_IN_COLLISION, "the target point lies inside an obstacle"
        if p[2] > MAX_TOOL_HEIGHT:
            return Status.UNREACHABLE_GOAL, f"the target is higher than {MAX_TOOL_HEIGHT} m"
        why = unreachable_reason(ctx, q_start, p[:2], MAX_HORIZONTAL_REACH)
        if why is not None:
            return Status.UNREACHABLE_GOAL, why
    if goal.base is not None:
        x, y, th = goal.base
        ths = [th] if th is not None else np.linspace(-np.pi, np.pi, 16, endpoint=False)
        clr = max(
            footprint_clearance(ctx.costmap, robot.footprint_circles, [[x, y, t]])[0] for t in ths
        )
        if clr < 0:
            return Status.GOAL_IN_COLLISION, "the goal base pose collides with the map"
        why = unreachable_reason(ctx, q_start, ctx.footprint_centre([x, y, ths[0]]), 0.5)
        if why is not None:
            return Status.UNREACHABLE_GOAL, why
    return None
