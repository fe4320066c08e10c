"""Verify stage: coal checks of a timed motion on the URDF collision geometry."""

from wbmp.planning.verify.coal_check import MotionVerifier

__all__ = ["MotionVerifier"]
