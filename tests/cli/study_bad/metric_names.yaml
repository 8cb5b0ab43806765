# Unknown metrics, with suggestions.
config: ../../../examples/one_link.yaml
parameters:
  - path: links[0].mass
    values: [1, 2]
metrics: [W_in, positive_work.Fa_2, energy_residue, final.phi_1]

# expect: study_bad/metric_names.yaml:6:17: metrics[1]: unknown metric 'positive_work.Fa_2'; did you mean 'positive_work.Fa_1'?
# expect: study_bad/metric_names.yaml:6:37: metrics[2]: unknown metric 'energy_residue'; did you mean 'energy_residual'?
# expect-lines: 2
