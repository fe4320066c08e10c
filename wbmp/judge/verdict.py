"""The judge's answer: a :class:`Verdict` made of :class:`Violation` s."""

from __future__ import annotations

from dataclasses import dataclass, field

#: every check the judge may run, in the order it reports them
CHECKS = (
    "status",
    "times",
    "start",
    "rest",
    "joint_position",
    "velocity",
    "acceleration",
    "wheel_rim",
    "slip",
    "continuity",
    "goal_position",
    "goal_orientation",
    "base_goal",
    "collision_map",
    "collision_truth",
    "self_collision",
)
#: the checks every document with a motion gets, whatever its status and map
KINEMATIC_CHECKS = CHECKS[: CHECKS.index("continuity") + 1]
#: the checks about the motion itself (not about reaching the goal or the claim)
MOTION_CHECKS = tuple(
    c for c in CHECKS if c not in ("status", "goal_position", "goal_orientation", "base_goal")
)


@dataclass(frozen=True)
class Violation:
    """One failed check.

    Attributes
    ----------
    check : str
        One of :data:`CHECKS`.
    t : float or None
        Time (s from the start of the motion) where it is worst; None when not timed.
    part : str
        Which joint, geometry, obstacle or quantity (``"base_box / the map"``, ``"ulm_q2"``).
    amount : float
        The measured value (m, rad, m/s, ... or a ratio to the limit, as ``message`` says).
    limit : float
        What the check allows, in the same unit.
    message : str
        One human line: what, when, which part, by how much.
    """

    check: str
    t: float | None
    part: str
    amount: float
    limit: float
    message: str

    def to_dict(self) -> dict:
        return {
            "check": self.check,
            "t": self.t,
            "part": self.part,
            "amount": self.amount,
            "limit": self.limit,
            "message": self.message,
        }


@dataclass(frozen=True)
class Verdict:
    """What :func:`wbmp.judge.judge` found.

    Attributes
    ----------
    ok : bool
        Every check that ran passed, the goal checks included (False for a document
        that does not claim ``solved``).
    violations : tuple of Violation
    figures : dict
        Measured figures, None when not measurable: ``motion_time_s``,
        ``base_path_length_m``, ``arm_path_length_rad``, ``min_clearance_map_m``,
        ``min_clearance_truth_m``, ``min_clearance_m`` (the smaller of both),
        ``min_self_distance_m``, ``tool_error_m``, ``orientation_error_rad``,
        ``base_goal_error_m``, ``lateral_slip_m``, ``max_lateral_speed_mps``,
        ``limit_ratio``, ``accel_ratio``, ``wheel_ratio`` (largest / limit),
        ``continuity_error``, ``checked_poses``, ``cpu_s``.
    checks : tuple of str
        The checks that ran.
    status : str
        The document's status.
    is_run : bool
        The document is a run (it has ``replans``).
    """

    ok: bool
    violations: tuple = ()
    figures: dict = field(default_factory=dict)
    checks: tuple = ()
    status: str = ""
    is_run: bool = False

    @property
    def safe(self) -> bool:
        """The motion itself passed every motion check that ran (goal and claim aside):
        e.g. a run that stopped, ``unreachable_goal``, at rest and without contact."""
        return not any(v.check in MOTION_CHECKS for v in self.violations)

    def lines(self) -> list:
        """One line per violation."""
        return [v.message for v in self.violations]

    def to_dict(self) -> dict:
        return {
            "ok": self.ok,
            "safe": self.safe,
            "status": self.status,
            "is_run": self.is_run,
            "checks": list(self.checks),
            "violations": [v.to_dict() for v in self.violations],
            "figures": dict(self.figures),
        }
