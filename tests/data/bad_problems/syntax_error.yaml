# Broken on purpose: unclosed bracket.
name: x
start:
  base: [1, 1, 0
goal: {}
