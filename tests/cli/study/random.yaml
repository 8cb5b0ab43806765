# A random design: a uniform, a log-uniform and a normal parameter, and a list.
config: ../../../examples/one_link.yaml
set: {simulation.t_end: 0.05}
parameters:
  - path: links[0].mass
    distribution: {type: uniform, low: 0.5, high: 2}
  - path: links[0].stiffness
    distribution: {type: log-uniform, low: 1.0e3, high: 1.0e5}
  - path: links[0].initial.phi_rate
    distribution: {type: normal, mean: 2, sd: 0.1}
  - path: simulation.method
    values: [bdf, adams]
design: {type: random, samples: 400, seed: 7}
