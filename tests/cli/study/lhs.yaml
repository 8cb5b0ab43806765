# A Latin hypercube of 20 runs: a uniform and a log-uniform distribution, a continuous range.
config: ../../../examples/one_link.yaml
set: {simulation.t_end: 0.05}
parameters:
  - path: links[0].mass
    distribution: {type: uniform, low: 0.5, high: 2}
  - path: links[0].stiffness
    distribution: {type: log-uniform, low: 1.0e3, high: 1.0e5}
  - path: links[0].damping
    range: {from: 0, to: 10}
design: {type: lhs, samples: 20, seed: 3}
