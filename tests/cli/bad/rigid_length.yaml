# The rigid length mode: delta, an initial length and rate, and an axial force on a rigid
# link; simulation.order other than 5 or 8.
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
    length: {mode: rigid, delta: 0.01}
  - name: shank
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43
    length: {mode: rigid}
    initial: {length: 0.44, length_rate: 0.1}
    force: {axial: 10.0}
simulation:
  t_end: 1.0
  method: erk
  order: 7

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/rigid_length.yaml:9:27: links[0].length.delta: a rigid link keeps l = rest_length: delta(t) needs 'mode: prescribed'
# expect: bad/rigid_length.yaml:16:15: links[1].initial.length: the length of a rigid link is rest_length at all times: remove initial.length
# expect: bad/rigid_length.yaml:16:29: links[1].initial.length_rate: the length of a rigid link is rest_length at all times: remove initial.length_rate
# expect: bad/rigid_length.yaml:17:13: links[1].force.axial: the length of a rigid link is imposed: its axial force is an output, F_2 (remove force.axial, or make the link elastic)
# expect: bad/rigid_length.yaml:21:10: simulation.order: must be 5 or 8 (the orders of method erk), found 7
# expect-lines: 5
