"""Timing stage: a C¹ non-holonomic path through the knots and TOPP-RA with exact base
constraints (path, constraints and algorithm kept apart, as toppra does)."""

# first: toppra's own import of matplotlib.pyplot is deferred (see toppra_import)
from wbmp.planning.timing import toppra_import  # noqa: F401
