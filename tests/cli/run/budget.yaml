# A run whose step budget runs out: exosim run must fail with CV_TOO_MUCH_WORK, exit 3,
# and keep the rows up to the failure (check_run_io.py).
gravity: [-9.81, 0, 0]
links:
  - name: rod
    mass: 1.0
    inertia: 0.02
    com_ratio: 0.5
    rest_length: 0.5
    stiffness: 1.0e4
    initial: {phi: 2.5}
simulation:
  t_end: 2.0
  dt_out: 0.01
  max_steps: 200
