"""Goal stage: whole-body goal configurations by IK (OSQP), ranked by route length."""

from wbmp.planning.goal.ik import GoalOptions, iter_goal_configurations

__all__ = ["GoalOptions", "iter_goal_configurations"]
