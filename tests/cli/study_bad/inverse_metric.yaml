# An inverse metric needs the study's inverse; a misspelt one gets "did you mean".
config: ../../../examples/gait/leg_swing.yaml
set: {simulation.t_end: 0.1}
parameters:
  - path: links[1].mass
    values: [4, 5]
metrics: [W_in, inverse.peak.*]

# expect: study_bad/inverse_metric.yaml:7:17: metrics[1]: the metric 'inverse.peak.*' is of the inverse dynamics: the study needs its inverse: {motion: FILE}
# expect-lines: 1
