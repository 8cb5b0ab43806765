# Two links with the same name.
links:
  - name: leg
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
  - name: leg
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/duplicate_name.yaml:8:11: links[1].name: duplicate link name 'leg'
# expect-exit: 2
# expect-lines: 1
