"""The world point clouds of a built world, back-projected from their depth images on demand.

A world keeps the clouds of the frames it was built from (simulated Kinect views, depth
files, bag images, point-cloud files) for viewers only: planning never reads them. A
640 × 480 frame's cloud is ~0.3 M points (7 MB); back-projecting it costs about as much
as a fifth of the frame's fusion. :class:`FrameClouds` keeps each depth frame instead
(its image, intrinsics and pose) and back-projects it on first access, the same
:func:`wbmp.perception.camera.backproject` call, so the cloud is bit for bit the one an
eager build made.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from wbmp.perception.camera import backproject


class FrameClouds(Sequence):
    """A sequence of world point clouds (N, 3) m, each computed on first access.

    Items are added with :meth:`add_depth` (a depth frame: back-projected when first
    read, then kept) or :meth:`add_points` (a cloud as is). Indexing, iteration,
    ``len`` and ``np.vstack(clouds)`` work as on a list of arrays.
    """

    def __init__(self):
        self._items: list = []

    def add_depth(self, depth, intr, T_world_cam) -> None:
        """Add the cloud of a depth image (H, W) m seen with ``intr`` from ``T_world_cam``
        (4, 4). The image is kept as given: the caller must not change it afterwards."""
        self._items.append((depth, intr, np.array(T_world_cam, float)))

    def add_points(self, points) -> None:
        """Add a world cloud (N, 3) m as it is."""
        self._items.append(np.asarray(points))

    def extend(self, other: FrameClouds) -> None:
        """Append the items of ``other`` (computed ones as they are, pending ones pending)."""
        self._items.extend(other.items())

    def items(self) -> list:
        """The items as held: clouds (N, 3) and pending ``(depth, intr, T)`` frames."""
        return list(self._items)

    def pending(self) -> int:
        """Number of frames not back-projected yet."""
        return sum(isinstance(item, tuple) for item in self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(len(self)))]
        item = self._items[i]
        if isinstance(item, tuple):
            item = backproject(*item)
            self._items[i] = item
        return item
