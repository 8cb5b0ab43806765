# A parent that names no link.
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
  - name: shank
    parent: thihg
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/unknown_parent.yaml:9:13: links[1].parent: unknown link 'thihg'; did you mean 'thigh'? (a parent is 'base' or the name of an earlier link)
# expect-exit: 2
# expect-lines: 1
