# A distribution in a grid, a range without steps in a grid.
config: ../../../examples/one_link.yaml
parameters:
  - path: links[0].mass
    distribution: {type: uniform, low: 1, high: 2}
  - path: links[0].stiffness
    range: {from: 1.0e3, to: 1.0e5}
design: {type: grid, seed: 3}

# expect: study_bad/design.yaml:4:5: parameters[0]: a distribution needs a random or lhs design (design: {type: random, samples: N})
# expect: study_bad/design.yaml:6:5: parameters[1]: a range in a grid needs its number of values (range.steps), or a random or lhs design
# expect: study_bad/design.yaml:8:22: design.seed: a grid has no seed: every combination is run
