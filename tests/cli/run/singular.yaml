# A rod released 57 degrees below the horizontal with default gravity (along -z) and no
# swing about the vertical: it falls straight through the bottom, psi = -pi/2, where the
# angle chart is singular. exosim run must stop there: exit 3, the error on stderr naming
# the link, the rows up to the stop kept (check_run_io.py).
links:
  - name: rod
    mass: 1.0
    inertia: 0.02
    com_ratio: 0.5
    rest_length: 0.5
    stiffness: 1.0e4
    initial: {psi: -1.0}
simulation:
  t_end: 2.0
  dt_out: 0.01
