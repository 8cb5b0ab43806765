# A misspelt key: exosim names the key it probably meant.
links:
  - name: rod
    mass: 1.0
    inertia: 0.01
    com_ratio: 0.5
    rest_length: 0.5
    stifness: 1.0e4

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/unknown_key.yaml:8:5: links[0].stifness: unknown key 'stifness'; did you mean 'stiffness'?
# expect-exit: 2
# expect-lines: 1
