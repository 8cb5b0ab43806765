#shard 2/3
config: base.yaml
set: {simulation.t_end: 0.05, "links[0].initial.psi": -1.2}
parameters:
  - path: links[0].mass
    distribution: {type: normal, mean: 2, sd: 0.1}
  - path: links[0].stiffness
    distribution: {type: log-uniform, low: 1.0e3, high: 1.0e5}
  - {path: simulation.method, values: [bdf, adams, erk, auto]}
design: {type: random, samples: 50, seed: 7}
metrics: [W_in, D, energy_residual, steps, rhs_evals, t_final, final.psi_1, max.l_1, min.l_1, peak.Fa_1]
