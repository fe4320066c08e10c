"""Seed stage: a coarse hybrid-A* lattice search for the base route, arm interpolated."""

from wbmp.planning.seed.lattice import SeedOptions
from wbmp.planning.seed.plan import plan_seed

__all__ = ["SeedOptions", "plan_seed"]
