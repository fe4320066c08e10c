"""wbmp.bench."""
