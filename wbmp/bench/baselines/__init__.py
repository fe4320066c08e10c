"""Baseline planners of ``wbmp bench``: ``ompl`` (RRTConnect), ``sequential`` (base, then arm)."""
