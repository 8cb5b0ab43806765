# Every model parameter out of its range (the ranges are exodyn::validate's).
links:
  - name: rod
    mass: -1
    inertia: -0.01
    com_ratio: 1.5
    rest_length: 0
    stiffness: -1.0e4
    damping: -2.0

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/out_of_range.yaml:4:11: links[0].mass: must be > 0 [kg], found -1
# expect: bad/out_of_range.yaml:5:14: links[0].inertia: must be >= 0 [kg m^2], found -0.01
# expect: bad/out_of_range.yaml:6:16: links[0].com_ratio: must be in [0, 1], found 1.5
# expect: bad/out_of_range.yaml:7:18: links[0].rest_length: must be > 0 [m], found 0
# expect: bad/out_of_range.yaml:8:16: links[0].stiffness: must be >= 0 [N/m], found -1.0e4
# expect: bad/out_of_range.yaml:9:14: links[0].damping: must be >= 0 [N s/m], found -2.0
# expect-exit: 2
# expect-lines: 6
