# A design study (exosim sweep, docs/sweep.md): the knee links of examples/two_legs.yaml
# against the work of the motors. Each shank's length is imposed, Δl = A sin(ωt + p): the
# parameters are the amplitude A of the left knee link's Δl and the stiffness of the left
# thigh link that carries it (the elastic link above the knee), on a grid of 5 x 5 runs.
#
#   exosim sweep examples/studies/knee_link.yaml -o knee_sweep       # 25 runs, a few seconds
#   /usr/bin/python3 tools/plot_sweep.py knee_sweep/results.csv -o docs/img/sweep_knee.png
#
# The table has one row per run: the parameters, the status, and the metrics below: the
# energy balance, and each actuator's positive and negative work (what recuperation could
# recover), e.g. positive_work.F_2, the work of the force that imposes the knee link's length.
config: ../two_legs.yaml
set:
  simulation.t_end: 2.4          # s: two gait cycles
parameters:
  - path: links[0].stiffness     # N/m: the left thigh's axial spring
    name: thigh_stiffness
    range: {from: 2.0e4, to: 2.0e5, steps: 5, scale: log}
  - path: links[1].length.delta.sine.amplitude   # m: the left knee link's Δl amplitude
    name: knee_amplitude
    range: {from: 0.0, to: 0.02, steps: 5}
design: grid
metrics:
  - W_in
  - D
  - energy_residual
  - positive_work.*
  - negative_work.*
  - peak.F_2                      # N: the largest force imposing the knee link's length
  - peak_power.F_2                # W
