# A parent must come earlier in the list (links are in topological order).
links:
  - name: thigh
    parent: shank
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
  - name: shank
    parent: base
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/parent_not_earlier.yaml:4:13: links[0].parent: must be the base or an earlier link, found link 2 'shank'
# expect-exit: 2
# expect-lines: 1
