links:
  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5, stiffness: 1.0e12}
  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5}
simulation: {t_end: 1.0e9, dt_out: 1.0e-6}
