# A length must be positive.
links:
  - {mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5, initial: {length: 0}}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/initial_length.yaml:3:84: links[0].initial.length: must be > 0 [m], found 0
# expect-exit: 2
# expect-lines: 1
