"""Execution check: tracking a timed motion from encoder odometry in simulation."""
