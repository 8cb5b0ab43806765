config: ../base.yaml
parameters:
  - path: links[0].damping
    range: {from: 0, to: 10}
  - path: links[0].stiffness
    range: {from: 1.0e3, to: 1.0e9, scale: log}
  - path: simulation.order
    values: [5, 8]
design: {type: lhs, samples: 20, seed: 3}
