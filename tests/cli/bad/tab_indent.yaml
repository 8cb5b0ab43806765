# A tab in the indentation (YAML allows spaces only).
links:
	- {mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/tab_indent.yaml:3:2: syntax error: illegal block entry (a tab in the indentation: YAML indents with spaces only)
# expect-exit: 2
# expect-lines: 1
