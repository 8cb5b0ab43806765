# The same key twice in one map (YAML parsers silently keep one of them).
links:
  - name: rod
    mass: 1.0
    inertia: 0.01
    com_ratio: 0.5
    rest_length: 0.5
    mass: 2.0

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/duplicate_key.yaml:8:5: links[0].mass: duplicate key 'mass' (first at line 4, column 5)
# expect-exit: 2
# expect-lines: 1
