# A key without a value.
links:
  - name: rod
    mass:
    inertia: 0.01
    com_ratio: 0.5
    rest_length: 0.5

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/null_value.yaml:4:5: links[0].mass: expected a number [kg], found nothing (null)
# expect-exit: 2
# expect-lines: 1
