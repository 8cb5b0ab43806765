# A sequence where a map is expected, and a map where a number is expected.
links:
  - name: rod
    mass: {value: 1.0}
    inertia: 0.01
    com_ratio: 0.5
    rest_length: 0.5
    initial: [0.1, -1.0]

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/wrong_shape.yaml:4:11: links[0].mass: expected a number [kg], found a map
# expect: bad/wrong_shape.yaml:8:14: links[0].initial: expected a map of initial values (phi, psi, length, phi_rate, psi_rate, length_rate), found a sequence of 2 items
# expect-exit: 2
# expect-lines: 2
