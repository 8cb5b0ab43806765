# Errors found against the base config: a parameter's key path, a fixed value, a metric.
config: ../../../examples/one_link.yaml
set:
  links[0].damping: -2
parameters:
  - path: links[0].mas
    values: [1, 2]
metrics: [W_in, positive_work.Fa_2, energy_residue]

# expect: study_bad/against_config.yaml:4:3: set: the base config: study_bad/../../../examples/one_link.yaml: links[0].damping: must be >= 0 [N s/m], found -2
# expect-lines: 1
