# A design study of the inverse dynamics (exosim sweep with `inverse`, docs/sweep.md): the
# telescopic shank of examples/gait/leg_swing.yaml, whose length is imposed as
# Δl = A sin(ωt + p) at the gait's frequency, against what the hip and knee motors must
# deliver to move the leg along the measured gait cycle of examples/gait (walk_cycle.csv).
# The parameters are the amplitude A and the phase p of the shank's Δl, on a 5 x 4 grid;
# each run is `exosim inverse` of its config with the settings of examples/gait/README.md.
#
#   exosim sweep examples/studies/gait_inverse.yaml -o gait_sweep     # 20 runs, under a second
#
# The table has one row per run: the parameters, the status, and for each actuator (tau1_1
# the hip flexion motor, tau1_2 the knee motor, F_1 and F_2 the forces that impose the links'
# lengths) its peak effort and its positive and negative work over the cycle.
config: ../gait/leg_swing.yaml
inverse:
  motion: ../gait/walk_cycle.csv
  angles: deg
  filter_hz: 6                    # Hz: the cutoff of OpenSim's own inverse dynamics of the trial
parameters:
  - path: links[1].length.delta.sine.amplitude   # m
    name: shank_amplitude
    range: {from: 0.0, to: 0.02, steps: 5}
  - path: links[1].length.delta.sine.phase       # deg (the config's angles: deg)
    name: shank_phase
    values: [-108, -18, 72, 162]
metrics:
  - inverse.peak.*
  - inverse.peak_power.*
  - inverse.positive_work.*
  - inverse.negative_work.*
  - inverse.max_abs_residual
