# Each item of links must be a map.
links:
  - {mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}
  - rod

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/link_not_map.yaml:4:5: links[1]: expected a map of link parameters (mass, inertia, com_ratio, rest_length, ...), found the string 'rod'
# expect-exit: 2
# expect-lines: 1
