"""Optimise stage: the fixed-structure trajectory NLP and the SCP loop around IPOPT."""

from wbmp.planning.optimise.trajopt import GoalSpec, TrajectoryOptimiser, TrajoptOptions

__all__ = ["GoalSpec", "TrajectoryOptimiser", "TrajoptOptions"]
