"""Planning: goal configurations, lattice seed, CasADi trajectory optimisation, TOPP-RA
timing and coal verification (docs/design.md §1)."""

from wbmp.planning.planner import Planner, PlannerOptions, plan

__all__ = ["Planner", "PlannerOptions", "plan"]
