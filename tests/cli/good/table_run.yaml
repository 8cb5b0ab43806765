# exosim run driven by CSV tables (checked by check_run.py --table-column): an open-loop
# torque from a linear table on link 1, and link 2's length imposed by a periodic cubic
# table. Gravity along -x: the hanging pendulum is at phi = pi, psi = 0.
gravity: [-9.81, 0, 0]
links:
  - name: upper
    mass: 2.0
    inertia: 0.04
    com_ratio: 0.5
    rest_length: 0.5
    stiffness: 2.0e4
    damping: 5.0
    initial: {phi: 3.0, psi: 0.1}
    force:
      phi: {table: {file: tables/torque.csv}}       # linear (the default)
  - name: lower
    mass: 1.0
    inertia: 0.02
    com_ratio: 0.5
    rest_length: 0.4
    length:
      mode: prescribed
      delta: {table: {file: tables/delta.csv, periodic: true}}   # cubic (the default for delta)
    initial: {phi: 3.1, psi: 0.05}
simulation:
  t_end: 2.0
  dt_out: 0.01
  method: adams
  rtol: 1.0e-9
  atol: [1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9]
