"""Velocity and acceleration limits of the RobuTER/ULM (docs/design.md §2)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from wbmp.errors import InputError


def _arm6(value, name: str) -> tuple[float, ...]:
    arr = np.broadcast_to(np.asarray(value, dtype=float), (6,))
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise InputError(
            f"expected 6 positive finite numbers, got {np.asarray(value).tolist()}", field=name
        )
    return tuple(float(v) for v in arr)


@dataclass(frozen=True)
class RobotLimits:
    """Kinematic limits used by the optimiser, TOPP-RA and the checks.

    Attributes
    ----------
    base_speed : float
        Forward speed bound |v| in m/s (Table 1.2: 1.0).
    base_yaw_rate : float
        Yaw rate bound |ω| in rad/s.
    base_accel : float
        Forward acceleration bound in m/s² (IV.4.2.1: 2.5).
    base_yaw_accel : float
        Yaw acceleration bound in rad/s² (IV.4.2.1: 3.2).
    wheel_rim_speed : float
        Bound on each drive wheel's rim speed |v ± l·ω| in m/s (1.2, assumed).
    arm_speed : tuple of 6 float
        Arm joint speed bounds in rad/s.
    arm_accel : tuple of 6 float
        Arm joint acceleration bounds in rad/s².
    """

    base_speed: float = 1.0
    base_yaw_rate: float = 1.0
    base_accel: float = 2.5
    base_yaw_accel: float = 3.2
    wheel_rim_speed: float = 1.2
    arm_speed: tuple = field(default=(1.0,) * 6)
    arm_accel: tuple = field(default=(2.0,) * 6)

    def __post_init__(self):
        for name in (
            "base_speed",
            "base_yaw_rate",
            "base_accel",
            "base_yaw_accel",
            "wheel_rim_speed",
        ):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not np.isfinite(v) or v <= 0:
                raise InputError(f"expected a positive number, got {v!r}", field=f"limits.{name}")
            object.__setattr__(self, name, float(v))
        object.__setattr__(self, "arm_speed", _arm6(self.arm_speed, "limits.arm_speed"))
        object.__setattr__(self, "arm_accel", _arm6(self.arm_accel, "limits.arm_accel"))

    def replace(self, **overrides) -> RobotLimits:
        """Return a copy with some fields replaced (unknown names raise InputError)."""
        names = {f.name for f in dataclasses.fields(self)}
        for k in overrides:
            if k not in names:
                raise InputError(
                    f"unknown limit {k!r}; expected one of {sorted(names)}", field=f"limits.{k}"
                )
        return dataclasses.replace(self, **overrides)

    def velocity_vector(self) -> np.ndarray:
        """Per-coordinate speed bounds (9,) for the path parameterisation's box part.

        Base x/y get ``base_speed`` (the exact forward-speed constraint is separate),
        θ gets ``base_yaw_rate``, arm joints ``arm_speed``.
        """
        return np.array([self.base_speed, self.base_speed, self.base_yaw_rate, *self.arm_speed])

    def to_dict(self) -> dict:
        """Plain-data view (lists instead of tuples) for YAML/JSON."""
        d = dataclasses.asdict(self)
        d["arm_speed"] = list(d["arm_speed"])
        d["arm_accel"] = list(d["arm_accel"])
        return d
