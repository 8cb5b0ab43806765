# A grid of 3 x 4 x 2 one-link runs (cli.sweep.*): a list, a linear range, a log range.
config: ../../../examples/one_link.yaml
set:
  simulation.t_end: 0.05
  simulation.dt_out: 0.01
parameters:
  - path: links[0].mass
    values: [0.5, 1, 2.5]
  - path: links[0].force.axial.sine.amplitude
    name: F0
    range: {from: 0, to: 30, steps: 4}
  - path: links[0].stiffness
    range: {from: 1.0e3, to: 1.0e5, steps: 2, scale: log}
metrics: [W_in, D, energy_residual, positive_work.*, negative_work.*, peak.Fa_1, peak_power.Fa_1, final.psi_1, max.l_1, min.l_1, steps]
