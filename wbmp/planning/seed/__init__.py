"""Seed stage: a coarse hybrid-A* lattice search for the base route, arm interpolated."""

from wbmp.planning.seed.lattice import SeedOptions, plan_seed

__all__ = ["SeedOptions", "plan_seed"]
