# rest_length is required; the message points at the link.
links:
  - name: rod
    mass: 1.0
    inertia: 0.01
    com_ratio: 0.5

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/missing_required.yaml:3:5: links[0].rest_length: missing required key 'rest_length' (the unstretched length [m])
# expect-exit: 2
# expect-lines: 1
