# exosim inverse per run (cli.sweep.inverse): the telescopic shank of the gait example, its
# Δl amplitude and phase on a 3 x 2 grid, the inverse dynamics of the measured gait cycle
# (the settings of examples/gait/README.md), and besides, a short forward run of each design.
config: ../../../examples/gait/leg_swing.yaml
set:
  simulation.t_end: 0.05
inverse:
  motion: ../../../examples/gait/walk_cycle.csv
  angles: deg
  filter_hz: 6
  stencil: 5
parameters:
  - path: links[1].length.delta.sine.amplitude
    name: amplitude
    values: [0, 0.01, 0.02]
  - path: links[1].length.delta.sine.phase
    name: phase
    values: [-18, 72]
metrics: [W_in, inverse.peak.*, inverse.peak_speed.*, inverse.peak_power.*, inverse.rms.*,
          inverse.positive_work.*, inverse.negative_work.*, inverse.max_abs_residual,
          inverse.max_abs_generalized_force]
