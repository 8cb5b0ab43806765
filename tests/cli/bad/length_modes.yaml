# The length block: delta on an elastic link, an axial force and an initial length on a
# prescribed one, a prescribed link without delta, a misspelt mode, a length that would
# fall to zero, and a number where the block belongs.
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
    length: {delta: {sine: {amplitude: 0.01, omega: 5.0}}}
  - name: shank
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43
    length: {mode: prescribed, delta: {sine: {amplitude: 0.01, omega: 5.0}}}
    initial: {length: 0.44, length_rate: 0.1}
    force: {axial: 10.0}
  - name: foot
    mass: 1.09
    inertia: 0.0098
    com_ratio: 0.5
    rest_length: 0.2
    length: {mode: prescribed}
  - name: toe
    mass: 0.1
    inertia: 0.0001
    com_ratio: 0.5
    rest_length: 0.05
    length: {mode: presribed, delta: 0.0}
  - name: heel
    mass: 0.1
    inertia: 0.0001
    com_ratio: 0.5
    rest_length: 0.05
    length: {mode: prescribed, delta: {sine: {offset: -0.03, amplitude: 0.03, omega: 1.0}}}
  - name: tip
    mass: 0.1
    inertia: 0.0001
    com_ratio: 0.5
    rest_length: 0.05
    length: 0.06

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/length_modes.yaml:10:14: links[0].length.delta: delta imposes the length, which needs 'mode: prescribed'; the length of an elastic link (the default mode) is a degree of freedom
# expect: bad/length_modes.yaml:17:15: links[1].initial.length: the length of a prescribed link is imposed, rest_length + delta(t): its initial length is rest_length + delta(0); remove initial.length
# expect: bad/length_modes.yaml:17:29: links[1].initial.length_rate: the length of a prescribed link is imposed, rest_length + delta(t): its initial length rate is delta'(0); remove initial.length_rate
# expect: bad/length_modes.yaml:18:13: links[1].force.axial: the length of a prescribed link is imposed: its axial force is an output, F_2 (remove force.axial, or make the link elastic)
# expect: bad/length_modes.yaml:24:13: links[2].length.delta: missing required key 'delta' (the imposed length change delta(t) = l(t) - rest_length [m], which mode: prescribed needs)
# expect: bad/length_modes.yaml:30:20: links[3].length.mode: expected elastic, prescribed or rigid, found the string 'presribed'; did you mean 'prescribed'?
# expect: bad/length_modes.yaml:36:39: links[4].length.delta: the imposed length rest_length + delta(t) must stay > 0 [m]; it falls to -0.01 m (rest_length 0.05 m)
# expect: bad/length_modes.yaml:42:13: links[5].length: expected a map of length settings (mode, delta), found the number 0.06; the unstretched length is 'rest_length', the initial one 'initial.length'
# expect-lines: 8
