# A run far too long to finish (t_end = 1e9 s): the SIGINT test (sigint.sh) interrupts it.
# A conical pendulum on a stiff spring, away from every singularity.
links:
  - name: rod
    mass: 1.0
    inertia: 0.02
    com_ratio: 0.5
    rest_length: 0.5
    stiffness: 1.0e4
    initial: {psi: -1.0, phi_rate: 2.0}
simulation:
  t_end: 1.0e9
  dt_out: 0.01
