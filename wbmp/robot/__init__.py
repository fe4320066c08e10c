"""wbmp.robot."""
