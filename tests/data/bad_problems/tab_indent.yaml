# Broken on purpose: a tab used for indentation.
start:
	base: [1, 1, 0]
