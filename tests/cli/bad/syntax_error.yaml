# A YAML syntax error: the flow sequence is never closed.
gravity: [0, 0, -9.81
links:
  - {mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/syntax_error.yaml:3:6: syntax error: end of sequence flow not found
# expect-exit: 2
# expect-lines: 1
