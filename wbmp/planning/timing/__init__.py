"""Timing stage: a C¹ non-holonomic path through the knots and TOPP-RA with exact base
constraints (path, constraints and algorithm kept apart, as toppra does)."""
