#set simulation.method=adams
links:
  - &l {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5, stiffness: 1.0e4,
        force: {axial: {table: {file: no_such.csv, interpolation: cubic, periodic: true, scale: 2}}}}
  - {<<: *l, parent: link1, length: {mode: elastic}}
simulation: {t_end: 1, method: bdf}
