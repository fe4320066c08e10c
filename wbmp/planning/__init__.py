"""wbmp.planning."""
