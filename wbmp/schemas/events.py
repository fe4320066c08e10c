"""Scene events of ``world.events`` (docs/design.md §3.2): obstacles added, removed, moved at times.

The planner is never told about them: ``wbmp run`` simulates the robot's Kinect
frames of the true scene at each time, and ``wbmp solve`` plans in the scene at
t = 0. :func:`check_event_names` replays the events in time order and rejects an
event naming no obstacle present at its time, and a duplicate name.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from wbmp.errors import InputError
from wbmp.schemas import checks as io
from wbmp.schemas.checks import Spec, number, pose7
from wbmp.schemas.checks import setattr_frozen as _set
from wbmp.schemas.obstacle import ObstacleSpec, obstacle_name

_KINDS = ("add", "remove", "move")


@dataclass(frozen=True, eq=False)
class MoveSpec(Spec):
    """``move: {name, pose}``: the named obstacle jumps to ``pose`` (7,)."""

    name: str
    pose: object

    def __post_init__(self):
        obstacle_name(self.name, "name")
        _set(self, "pose", pose7(self.pose, "pose"))


@dataclass(frozen=True, eq=False)
class EventSpec(Spec):
    """One scene change at ``at`` s from the start of the motion.

    Attributes
    ----------
    at : float
        Time in s, >= 0.
    add : ObstacleSpec or None
        A new obstacle (its ``name`` is optional, but must be new).
    remove : str or None
        Name of an obstacle present at that time.
    move : MoveSpec or None
        Name and new pose of an obstacle present at that time.
    """

    at: float
    add: object = None
    remove: object = None
    move: object = None

    def __post_init__(self):
        _set(self, "at", number(self.at, "at", minimum=0.0))
        given = [k for k in _KINDS if getattr(self, k) is not None]
        if len(given) != 1:
            raise InputError(
                f"expected exactly one of add / remove / move, got {given or 'none'}", field=""
            )
        if self.add is not None:
            _set(self, "add", io.spec(self.add, "add", ObstacleSpec))
        if self.remove is not None:
            obstacle_name(self.remove, "remove")
        if self.move is not None:
            _set(self, "move", io.spec(self.move, "move", MoveSpec))

    @property
    def kind(self) -> str:
        """``"add"``, ``"remove"`` or ``"move"``."""
        return next(k for k in _KINDS if getattr(self, k) is not None)

    @property
    def target(self) -> str | None:
        """The obstacle name the event refers to (None for an unnamed add)."""
        if self.add is not None:
            return self.add.name
        return self.remove if self.remove is not None else self.move.name

    def to_dict(self) -> dict:
        value = getattr(self, self.kind)
        return {"at": self.at, self.kind: io.plain(value)}


def parse_events(values, name: str = "events") -> tuple:
    """A tuple of :class:`EventSpec` from a list of mappings (None is empty)."""
    items = io.sequence(values, name)
    out = []
    for i, v in enumerate(items):
        if not isinstance(v, (Mapping, EventSpec)):
            raise InputError(f"expected a mapping, got {io.describe(v)}", field=f"{name}[{i}]")
        out.append(io.spec(v, f"{name}[{i}]", EventSpec))
    return tuple(out)


def check_event_names(obstacles, events) -> None:
    """Replay ``events`` in time order against the named ``obstacles``.

    Raises
    ------
    InputError
        On a duplicate obstacle name, or an event naming no obstacle present at its time.
    """
    present = set()
    for i, ob in enumerate(obstacles):
        if ob.name is None:
            continue
        if ob.name in present:
            raise InputError(f"duplicate obstacle name {ob.name!r}", field=f"obstacles[{i}].name")
        present.add(ob.name)
    order = sorted(range(len(events)), key=lambda i: (events[i].at, i))
    for i in order:
        ev = events[i]
        where = f"events[{i}]"
        if ev.kind == "add":
            if ev.target is not None and ev.target in present:
                raise InputError(
                    f"duplicate obstacle name {ev.target!r}: one is present at t = {ev.at:g} s",
                    field=f"{where}.add.name",
                )
            if ev.target is not None:
                present.add(ev.target)
            continue
        if ev.target not in present:
            known = ", ".join(sorted(present)) or "none"
            field = f"{where}.remove" if ev.kind == "remove" else f"{where}.move.name"
            raise InputError(
                f"no obstacle named {ev.target!r} at t = {ev.at:g} s (named then: {known})",
                field=field,
            )
        if ev.kind == "remove":
            present.discard(ev.target)


def obstacles_at(obstacles, events, t: float) -> list:
    """The obstacles (ObstacleSpec) present at time ``t`` s: events with ``at <= t`` applied.

    Parameters
    ----------
    obstacles : sequence of ObstacleSpec
        The scene at t = 0 (``world.obstacles``).
    events : sequence of EventSpec
    t : float
        Time in s from the start of the motion.
    """
    scene = list(obstacles)
    order = sorted(range(len(events)), key=lambda i: (events[i].at, i))
    for i in order:
        ev = events[i]
        if ev.at > t:
            break
        if ev.kind == "add":
            scene.append(ev.add)
        elif ev.kind == "remove":
            scene = [o for o in scene if o.name != ev.remove]
        else:
            scene = [o.replace(pose=ev.move.pose) if o.name == ev.move.name else o for o in scene]
    return scene


def event_times(events) -> list:
    """Sorted distinct event times in s."""
    return sorted({float(e.at) for e in events})
