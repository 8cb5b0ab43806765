# links is a list (each item starts with "- "), not a map.
links:
  mass: 1.0
  inertia: 0.01
  com_ratio: 0.5
  rest_length: 0.5

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/links_not_sequence.yaml:3:3: links: expected a sequence of links (one '- ' item per link), found a map
# expect-exit: 2
# expect-lines: 1
