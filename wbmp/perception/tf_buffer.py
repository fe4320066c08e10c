"""A tf buffer: the transforms of ``/tf`` and ``/tf_static``, looked up along the frame tree.

As in tf2 (T. Foote, "tf: The transform library", TePRA 2013): every transform
names a parent frame (``header.frame_id``) and a child frame (``child_frame_id``)
and gives the child's pose in the parent, ``T_parent_child``; the frames form a
tree. :meth:`TfBuffer.lookup` ``(target, source, t)`` returns ``T_target_source``
by walking from both frames up to their common ancestor.

A dynamic edge (``/tf``) is interpolated between the two samples around ``t``:
position linearly, rotation by spherical linear interpolation (K. Shoemake,
"Animating rotation with quaternion curves", SIGGRAPH 1985). Like tf2 it never
extrapolates: a time before the first or after the last sample of an edge has
no pose. A static edge (``/tf_static``) holds at every time. Frame names are
compared without a leading ``/`` (ROS 1 habit).

Times are integer nanoseconds (ROS ``sec * 10**9 + nanosec``), so that a stamp
read from an image equals the stamp of a transform written at the same instant.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wbmp.transforms import make_transform, quat_wxyz_to_matrix

__all__ = ["TfBuffer", "frame_name", "slerp_wxyz"]


def frame_name(name: str) -> str:
    """A tf frame name without its leading ``/`` (``"/odom"`` and ``"odom"`` are one frame)."""
    return str(name).lstrip("/")


def slerp_wxyz(q0, q1, u: float) -> np.ndarray:
    """Spherical linear interpolation of unit quaternions ``[w, x, y, z]`` (4,) at ``u`` in [0, 1].

    Takes the shorter arc (``q1`` is negated when ``q0 · q1 < 0``); nearly equal
    quaternions are interpolated linearly and normalised.
    """
    q0 = np.asarray(q0, float) / np.linalg.norm(q0)
    q1 = np.asarray(q1, float) / np.linalg.norm(q1)
    d = float(q0 @ q1)
    if d < 0.0:
        q1, d = -q1, -d
    if d > 0.9995:
        q = q0 + u * (q1 - q0)
        return q / np.linalg.norm(q)
    theta = np.arccos(min(d, 1.0))
    s = np.sin(theta)
    return (np.sin((1.0 - u) * theta) * q0 + np.sin(u * theta) * q1) / s


@dataclass
class _Edge:
    """One child frame's transforms in its parent: stamps (K,) ns, positions (K, 3), wxyz (K, 4)."""

    parent: str
    static: bool
    stamps: list = field(default_factory=list)
    positions: list = field(default_factory=list)
    quats: list = field(default_factory=list)
    _sorted: bool = True

    def add(self, stamp: int, position, quat_wxyz) -> None:
        if self.stamps and stamp < self.stamps[-1]:
            self._sorted = False
        self.stamps.append(int(stamp))
        self.positions.append(np.asarray(position, float).reshape(3))
        self.quats.append(np.asarray(quat_wxyz, float).reshape(4))

    def at(self, t: int):
        """``(T (4, 4), None)`` at ``t`` ns, or ``(None, reason)`` outside the samples."""
        if self.static:  # the last static transform of a child wins, as on /tf_static
            return make_transform(quat_wxyz_to_matrix(self.quats[-1]), self.positions[-1]), None
        if not self._sorted:
            order = np.argsort(self.stamps, kind="stable")
            self.stamps = [self.stamps[i] for i in order]
            self.positions = [self.positions[i] for i in order]
            self.quats = [self.quats[i] for i in order]
            self._sorted = True
        stamps = self.stamps
        if t < stamps[0] or t > stamps[-1]:
            span = f"{stamps[0] * 1e-9:.3f} .. {stamps[-1] * 1e-9:.3f} s"
            return None, f"t = {t * 1e-9:.3f} s is outside the samples ({span})"
        i = int(np.searchsorted(stamps, t, side="left"))
        if stamps[i] == t:
            p, q = self.positions[i], self.quats[i]
        else:
            u = (t - stamps[i - 1]) / (stamps[i] - stamps[i - 1])
            p = (1.0 - u) * self.positions[i - 1] + u * self.positions[i]
            q = slerp_wxyz(self.quats[i - 1], self.quats[i], u)
        return make_transform(quat_wxyz_to_matrix(q), p), None


class TfBuffer:
    """Transforms of a recording, by child frame; see the module docstring."""

    MAX_DEPTH = 256

    def __init__(self):
        self._edges: dict[str, _Edge] = {}
        self.conflicts = 0  # transforms ignored: a second parent for a child

    def add(self, parent: str, child: str, stamp_ns: int, position, quat_wxyz, static=False):
        """Record ``T_parent_child`` at ``stamp_ns``: position (3,) m, quaternion wxyz (4,)."""
        parent, child = frame_name(parent), frame_name(child)
        edge = self._edges.get(child)
        if edge is None:
            edge = self._edges[child] = _Edge(parent, bool(static))
        elif edge.parent != parent or edge.static != bool(static):
            self.conflicts += 1
            return
        edge.add(stamp_ns, position, quat_wxyz)

    @property
    def frames(self) -> list[str]:
        """Every frame named by a transform, sorted."""
        names = set(self._edges) | {e.parent for e in self._edges.values()}
        return sorted(names)

    def __len__(self) -> int:
        return sum(len(e.stamps) for e in self._edges.values())

    def _ancestors(self, frame: str) -> list[str]:
        chain = [frame]
        while chain[-1] in self._edges and len(chain) <= self.MAX_DEPTH:
            parent = self._edges[chain[-1]].parent
            if parent in chain:  # a loop in the recorded tree: stop there
                break
            chain.append(parent)
        return chain

    def _to_ancestor(self, chain, ancestor, t):
        """``T_ancestor_frame`` along ``chain`` (frame first), or ``(None, reason)``."""
        T = np.eye(4)
        for frame in chain:
            if frame == ancestor:
                return T, None
            E, why = self._edges[frame].at(t)
            if E is None:
                return None, f"{self._edges[frame].parent} -> {frame}: {why}"
            T = E @ T
        return T, None

    def lookup(self, target: str, source: str, t_ns: int):
        """``T_target_source`` (4, 4) at ``t_ns``, or ``(None, reason)``.

        Returns
        -------
        (T, None) or (None, str)
            The pose of ``source`` in ``target``; or why there is none (a frame
            no transform names, two unconnected trees, a time outside a dynamic
            edge's samples).
        """
        target, source = frame_name(target), frame_name(source)
        if target == source:
            return np.eye(4), None
        known = set(self.frames)
        for name in (target, source):
            if name not in known:
                return None, f"no transform names frame {name!r}"
        up_s, up_t = self._ancestors(source), self._ancestors(target)
        common = next((f for f in up_s if f in set(up_t)), None)
        if common is None:
            return None, f"frames {target!r} and {source!r} are not connected"
        T_cs, why = self._to_ancestor(up_s, common, t_ns)
        if T_cs is None:
            return None, why
        T_ct, why = self._to_ancestor(up_t, common, t_ns)
        if T_ct is None:
            return None, why
        return _inverse(T_ct) @ T_cs, None


def _inverse(T) -> np.ndarray:
    R, p = T[:3, :3], T[:3, 3]
    return make_transform(R.T, -R.T @ p)
