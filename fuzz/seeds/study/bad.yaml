config: ''
set: {links[: 1, simulation.t_end: ~}
parameters:
  - {path: index, values: [1, 1, .inf]}
  - {path: links[0].mass, range: {from: 2, to: 1, steps: 1}, values: [1]}
  - {path: links[0].mass, distribution: {type: normal, low: 1, sd: -1}}
design: {type: lhs, samples: 0, seed: -1}
metrics: []
