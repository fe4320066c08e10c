"""An obstacle of the problem's ``world:`` (docs/design.md §3): a box, cylinder or sphere
with a pose, and the rule for obstacle names (shared by ``world.obstacles`` and
``world.events``)."""

from __future__ import annotations

from dataclasses import dataclass

from wbmp.errors import InputError
from wbmp.schemas import checks as io
from wbmp.schemas.checks import Spec, choice, number, pose7, vector
from wbmp.schemas.checks import setattr_frozen as _set


def obstacle_name(value, name: str) -> str:
    """A non-empty obstacle name (text)."""
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"expected an obstacle name (text), got {io.describe(value)}", field=name)
    return value


@dataclass(frozen=True, eq=False)
class ObstacleSpec(Spec):
    """A ground-truth primitive: box {size}, cylinder {radius, height} or sphere {radius}.

    Attributes
    ----------
    type : str
        ``"box"``, ``"cylinder"`` or ``"sphere"``.
    pose : ndarray, shape (7,)
        World pose ``[x, y, z, qw, qx, qy, qz]`` of the centre (quaternion normalised).
    size : ndarray, shape (3,), optional
        Box edge lengths in m.
    radius, height : float, optional
        Cylinder / sphere radius and cylinder height in m (axis along local z).
    name : str, optional
        Name that ``world.events`` refer to (unique).
    """

    type: str
    pose: object
    size: object = None
    radius: float | None = None
    height: float | None = None
    name: str | None = None

    _PARAMS = {"box": ("size",), "cylinder": ("radius", "height"), "sphere": ("radius",)}

    def __post_init__(self):
        kind = choice(self.type, "type", tuple(self._PARAMS))
        if self.name is not None:
            obstacle_name(self.name, "name")
        _set(self, "pose", pose7(self.pose, "pose"))
        wanted = self._PARAMS[kind]
        for name in ("size", "radius", "height"):
            value = getattr(self, name)
            if name not in wanted:
                if value is not None:
                    raise InputError(
                        f"a {kind} has no {name}; expected {', '.join(wanted)}", field=name
                    )
            elif value is None:
                raise InputError(f"missing: a {kind} needs {', '.join(wanted)}", field=name)
            elif name == "size":
                _set(self, name, vector(value, 3, name, positive=True))
            else:
                _set(self, name, number(value, name, positive=True))

    def to_dict(self) -> dict:
        d = {"type": self.type, "pose": io.plain(self.pose)}
        d.update({k: io.plain(getattr(self, k)) for k in self._PARAMS[self.type]})
        if self.name is not None:
            d["name"] = self.name
        return d
