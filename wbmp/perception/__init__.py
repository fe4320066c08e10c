"""wbmp.perception."""
