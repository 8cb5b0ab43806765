# The last link has its COM at its proximal joint (com_ratio 0) and nothing distal to
# it: its length has no inertia, so the mass matrix is singular in every pose.
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
  - name: shank
    mass: 3.49
    inertia: 0.059
    com_ratio: 0
    rest_length: 0.43

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/singular.yaml:12:16: links[1].com_ratio:
# expect: the mass matrix is singular in every pose
# expect-exit: 2
# expect-lines: 1
