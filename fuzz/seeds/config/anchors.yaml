gravity: &g [-9.81, 0, 0]
links:
  - &l {mass: 1, inertia: 0.01}
  - {<<: *l, parent: link1}
