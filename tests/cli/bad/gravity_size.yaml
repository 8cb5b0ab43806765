# gravity must be a 3-vector.
gravity: [0, -9.81]
links:
  - {mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/gravity_size.yaml:2:10: gravity: expected a sequence of 3 numbers [m/s^2] such as [0, 0, -9.81], found a sequence of 2 items
# expect-exit: 2
# expect-lines: 1
