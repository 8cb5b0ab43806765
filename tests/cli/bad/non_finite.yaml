# Non-finite numbers in the model (checked by exodyn::validate) and in the state.
links:
  - name: rod
    mass: .nan
    inertia: 0.01
    com_ratio: 0.5
    rest_length: 0.5
    initial: {psi: -.inf}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/non_finite.yaml:4:11: links[0].mass: must be a finite number, found .nan
# expect: bad/non_finite.yaml:8:20: links[0].initial.psi: must be a finite number, found -.inf
# expect-exit: 2
# expect-lines: 2
