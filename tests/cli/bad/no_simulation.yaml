# exosim run needs a simulation block with t_end (exosim eval does not).
# command: run
links:
  - mass: 1.0
    inertia: 0.02
    com_ratio: 0.5
    rest_length: 0.5

# expect: bad/no_simulation.yaml:1:1: simulation: exosim run needs a 'simulation' block with at least t_end, the end time [s] (docs/config.md)
# expect-lines: 1
