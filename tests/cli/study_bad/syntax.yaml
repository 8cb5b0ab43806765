config: ../../../examples/one_link.yaml
parameters:
  - path: links[0].mass
    values: [1, 2
design: grid

# expect: study_bad/syntax.yaml:5:7: syntax error: end of sequence flow not found
