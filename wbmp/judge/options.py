"""What the judge accepts: its tolerances, one frozen dataclass."""

from __future__ import annotations

from dataclasses import dataclass

from wbmp.errors import InputError

#: how ``map_cells`` may be set
MAP_CELLS = ("auto", "always", "never")


@dataclass(frozen=True)
class JudgeOptions:
    """Tolerances of :func:`wbmp.judge.judge` (m, rad, s; defaults as documented in docs/judge.md).

    Attributes
    ----------
    contact : float
        Penetration (m) below which a pose is not called contact (clearance < -contact
        is a collision); at most 2e-4 m.
    max_travel : float
        Largest travel (m) of any robot point between two checked poses.
    limit_slack : float
        Relative slack on every speed and acceleration limit (0.01: 1 % over).
    position_slack : float
        Slack (rad) on the arm's joint-position limits.
    slip, lateral_speed : float
        Largest summed sideways displacement (m) and sideways speed (m/s) of the base.
    continuity : float
        Largest gap (m or rad) between a step of the positions and the integral of
        the velocities over it (trapezoid, corrected by the accelerations when given).
    start : float
        Largest difference (m or rad) between the first sample and the start.
    rest : float
        Largest speed (m/s, rad/s) at the first and the last sample.
    tool : float
        Smallest tool position tolerance (m) applied (the goal's when larger).
    base_position, base_heading : float
        Tolerances (m, rad) of the final base pose on ``goal.base``.
    far : float
        Clearances are capped here (m).
    map_cells : str
        ``"auto"``: check the map's occupied cells when the problem gives map data
        (``occupancy_map``, ``map``, ``depth_frames``, ``point_clouds``); ``"always"``:
        also the map the problem's primitives imply when it gives none; ``"never"``.
    """

    contact: float = 2e-4
    max_travel: float = 0.01
    limit_slack: float = 0.01
    position_slack: float = 1e-6
    slip: float = 0.01
    lateral_speed: float = 0.05
    continuity: float = 2e-3
    start: float = 1e-3
    rest: float = 1e-2
    tool: float = 1e-3
    base_position: float = 0.02
    base_heading: float = 0.05
    far: float = 0.5
    map_cells: str = "auto"

    def __post_init__(self):
        for name in self.__dataclass_fields__:
            if name == "map_cells":
                continue
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not v >= 0 or v != v:
                raise InputError(f"expected a number >= 0, got {v!r}", field=f"JudgeOptions.{name}")
        for name in ("contact", "max_travel", "far"):
            if not getattr(self, name) > 0:
                raise InputError("expected a number > 0", field=f"JudgeOptions.{name}")
        if self.contact > 2e-4:
            raise InputError(
                f"expected at most 2e-4 m, got {self.contact}", field="JudgeOptions.contact"
            )
        if self.map_cells not in MAP_CELLS:
            raise InputError(
                f"expected one of {', '.join(MAP_CELLS)}, got {self.map_cells!r}",
                field="JudgeOptions.map_cells",
            )
