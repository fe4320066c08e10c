"""wbmp.viz."""
