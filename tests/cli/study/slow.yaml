# 40 runs of about 0.05 s each (cli.sweep.sigint, cli.sweep.sigkill): long enough to be
# interrupted in the middle.
config: ../../../examples/three_link.yaml
set: {simulation.t_end: 15, simulation.dt_out: 0.1}
parameters:
  - path: links[0].mass
    range: {from: 7, to: 9, steps: 8}
  - path: links[1].stiffness
    values: [5.0e4, 1.0e5, 2.0e5, 4.0e5, 8.0e5]
metrics: [W_in, D, positive_work.*]
