"""What every planning stage shares: the planning context, the base costmap, batched
kinematics and self-collision capsules."""
