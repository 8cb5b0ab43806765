# exosim run needs t_end in the simulation block.
# command: run
links:
  - mass: 1.0
    inertia: 0.02
    com_ratio: 0.5
    rest_length: 0.5
simulation:
  dt_out: 0.01

# expect: bad/no_t_end.yaml:9:3: simulation.t_end: missing required key 't_end' (the end time [s], which exosim run needs)
# expect-lines: 1
