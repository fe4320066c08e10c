"""What the planners derive from one world: its costmap, verifier mesh and contexts.

A :class:`wbmp.perception.World` is a value (the maps); :class:`WorldIndex` is the data
derived from it, as pinocchio keeps ``Model`` and ``Data`` apart: the obstacle mask and
the coal verifier of the map (per robot model), the planning contexts (per clearance:
costmap, free-space components, route graphs) and the verifier of the true primitives
for the truth report. It is built lazily, once, by whoever owns it, and passed where it
is needed: the :class:`Planner` keeps one per world it built
(:class:`IndexedWorlds`), the bench keeps one per world it hands several planners, and
a run keeps the one of its changing map and tells it when a frame changed the map
(:meth:`WorldIndex.map_changed`).

The verifier checks the map and self-collision only: planning never reads the
ground-truth primitives (docs/design.md §3).
"""

from __future__ import annotations

import logging
import time
from collections import OrderedDict

from wbmp.perception.build import build_world
from wbmp.perception.world_cache import world_key
from wbmp.perception.world_map import sdf_mask
from wbmp.planning.core.context import PlanningContext
from wbmp.planning.core.kin import planner_kinematics
from wbmp.planning.verify.coal_check import MotionVerifier
from wbmp.planning.verify.truth import truth_verifier

log = logging.getLogger("wbmp")


class WorldIndex:
    """The planners' derived data of one world (see the module docstring).

    Parameters
    ----------
    world : wbmp.perception.World

    Attributes
    ----------
    world : World
    costmap : wbmp.perception.costmap.BaseCostmap or None
        The costmap new contexts use (the world's own, from a map file, or the one a run
        keeps up to date, :meth:`map_changed`); None: built from the obstacle mask.
    """

    def __init__(self, world):
        self.world = world
        self.costmap = world.costmap
        self._maps = {}  # (robot model, unknown_as) -> (mask, verifier)
        self._contexts = {}  # (robot model, unknown_as, clearance) -> PlanningContext
        self._truth = {}  # robot model -> verifier of the true primitives

    def context(self, robot, clearance: float) -> tuple[PlanningContext, MotionVerifier]:
        """(PlanningContext, MotionVerifier) of the world for ``robot`` and ``clearance`` (m).

        They depend only on the map (not on the query), so re-planning in the same world
        (another goal, another planner) reuses them; their build time is reported in the
        ``map`` stage.
        """
        world = self.world
        key = (robot.model_yaml, world.unknown_as)
        g = world.grid
        if key not in self._maps:
            mask = sdf_mask(g, world.unknown_as)
            # the broad phase reads the SDF (distance to occupied centres − res/2) where it looks
            verifier = MotionVerifier(robot, mask, g.origin, g.resolution, (), sdf=world.sdf.values)
            self._maps[key] = (mask, verifier)
        mask, verifier = self._maps[key]
        ckey = (*key, float(clearance))
        if ckey not in self._contexts:
            ctx = PlanningContext.build(
                robot,
                planner_kinematics(robot),
                world.sdf,
                mask,
                g.origin,
                g.resolution,
                clearance,
                costmap=self.costmap,
            )
            ctx.route_graphs()  # the Dijkstra graphs of goal ranking and seed, once
            self._contexts[ckey] = ctx
        return self._contexts[ckey], verifier

    def prepare(self, robot, clearance: float) -> None:
        """Build everything a first plan on this world would build: the context for
        ``robot`` and ``clearance`` (m), and its verifier's map mesh
        (:meth:`~wbmp.planning.verify.coal_check.MotionVerifier.prepare`). A planner that
        builds a world, or a benchmark that hands one to several planners, calls it in
        its map stage; a run's replans do not (their verifier's mesh is built on first
        use, where a query comes near the map)."""
        _, verifier = self.context(robot, clearance)
        verifier.prepare()

    def truth_verifier(self, robot) -> MotionVerifier | None:
        """The verifier of the world's true primitives alone (no map, built once;
        :func:`wbmp.planning.verify.truth.truth_verifier`); None without any."""
        key = robot.model_yaml
        if key not in self._truth:
            self._truth[key] = truth_verifier(self.world, robot)
        return self._truth[key]

    def map_changed(self, costmap=None) -> None:
        """The world's grid and SDF changed (a fused frame): drop the masks, verifiers and
        contexts; ``costmap``: the up-to-date costmap new contexts use (else built from the
        new mask)."""
        self._maps.clear()
        self._contexts.clear()
        self.costmap = costmap

    def use_costmap(self, costmap) -> None:
        """Contexts built from now on use ``costmap`` (the existing ones are kept)."""
        self.costmap = costmap


class IndexedWorlds:
    """The last ``maxsize`` worlds built in this process with their indexes, keyed by
    :func:`wbmp.perception.world_cache.world_key` (equal keys: the same world object).

    Parameters
    ----------
    maxsize : int
        Worlds kept (a 25 × 25 m house at 5 cm with its index is ~0.3 GB).
    """

    def __init__(self, maxsize: int = 2):
        if int(maxsize) < 1:
            raise ValueError(f"IndexedWorlds: maxsize must be >= 1, got {maxsize}")
        self.maxsize = int(maxsize)
        self._entries: OrderedDict = OrderedDict()
        self.hits = 0
        self.builds = 0

    def get(self, problem, robot=None, progress=None) -> tuple[WorldIndex, bool]:
        """``(index, built)``: the index (its ``world``) of ``problem``'s world, built only
        when not kept."""
        key = world_key(problem)
        if key in self._entries:
            self._entries.move_to_end(key)
            self.hits += 1
            log.info("%s: world reused (built once for this map source)", problem.name)
            return self._entries[key], False
        t = time.perf_counter()
        index = WorldIndex(build_world(problem, robot, progress=progress))
        self.builds += 1
        log.info("%s: world built in %.2f s", problem.name, time.perf_counter() - t)
        self._entries[key] = index
        while len(self._entries) > self.maxsize:
            self._entries.popitem(last=False)
        return index, True

    def of(self, world) -> WorldIndex | None:
        """The kept index of ``world`` (this very object), or None."""
        for index in self._entries.values():
            if index.world is world:
                return index
        return None

    def __len__(self) -> int:
        return len(self._entries)
