# Runs that fail: a mass the config refuses (invalid), a step budget too small (failed), an
# initial elevation at the angle chart's pole (singular); the others complete.
config: ../../../examples/one_link.yaml
set: {simulation.t_end: 0.2}
parameters:
  - path: links[0].mass
    values: [1, -1]
  - path: simulation.max_steps
    values: [100000, 3]
  - path: links[0].initial.psi
    values: [-1, -1.5698]
