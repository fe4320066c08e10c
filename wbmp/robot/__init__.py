"""Robot model: the 9-DoF RobuTER/ULM with pinocchio, coal and CasADi kinematics."""

from wbmp.robot.limits import RobotLimits
from wbmp.robot.robot import JOINT_NAMES, Robot, load_robot, resolve_model

__all__ = ["JOINT_NAMES", "Robot", "RobotLimits", "load_robot", "resolve_model"]
