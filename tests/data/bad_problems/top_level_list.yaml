# Broken on purpose: a list at the top level.
- start
- goal
