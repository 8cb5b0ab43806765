# 'base' names the fixed point O, and a name must not be empty.
links:
  - {name: base, mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}
  - {name: "", mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/reserved_name.yaml:3:12: links[0].name: 'base' is reserved for the fixed point O (a parent: base); choose another name
# expect: bad/reserved_name.yaml:4:12: links[1].name: a link name must not be empty
# expect-exit: 2
# expect-lines: 2
