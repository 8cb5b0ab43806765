# Bad values, ranges and distributions: every one reported.
config: ../../../examples/one_link.yaml
parameters:
  - path: links[0].mass
    values: [1, [2, 3], 1]
  - path: links[0].stiffness
    range: {from: 5.0e4, to: 1.0e3, steps: 3}
  - path: links[0].damping
    range: {from: 0, to: 2, steps: 1, scale: logarithmic}
  - path: links[0].inertia
    distribution: {type: normal, mean: 0.02}
  - path: links[0].rest_length
  - path: links[0].com_ratio
    values: [0.5]
    range: {from: 0.4, to: 0.6, steps: 2}

# expect: study_bad/values.yaml:5:17: parameters[0].values[1]: expected a number or a string, found a sequence of 2 items
# expect: study_bad/values.yaml:5:25: parameters[0].values[2]: duplicate value 1 (the same run twice)
# expect: study_bad/values.yaml:7:30: parameters[1].range.to: must be > from (50000), found 1000
# expect: study_bad/values.yaml:9:46: parameters[2].range.scale: expected linear or log, found the string 'logarithmic'
# expect: study_bad/values.yaml:11:19: parameters[3].distribution.sd: missing required key 'sd' (of a normal distribution)
# expect: study_bad/values.yaml:12:5: parameters[4]: a parameter needs its values: one of values, range or distribution
# expect: study_bad/values.yaml:13:5: parameters[5]: values, range and distribution are alternatives: give one
