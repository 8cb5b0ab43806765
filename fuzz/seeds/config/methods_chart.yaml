angles: deg
chart: {pole: -y, azimuth_zero: -z}
links:
  - {name: a, mass: 1, inertia: 0.01, com_ratio: 0.5, rest_length: 0.4, stiffness: 1000, damping: 2,
     joint: {type: universal, axes: [[1, 0, 0], [0, 1, 0]], motor: [1, 0]},
     initial: {theta: [10, 20], theta_rate: [0, 0]}}
  - {name: b, parent: a, mass: 1, inertia: 0.01, com_ratio: 0.5, rest_length: 0.4,
     joint: {type: hinge, axis: [0, 1, 0]}, length: {mode: rigid}}
  - {name: c, parent: a, mass: 1, inertia: 0.01, com_ratio: 0.5, rest_length: 0.4, stiffness: 1.0e12,
     joint: {type: chart}}
external_forces:
  - {link: b, at: 1.0, force: [0, 0, {sine: {amplitude: 5, omega: 1, phase: 0.5, offset: 1}}]}
simulation: {t_end: 2, dt_out: 0.05, method: auto, max_steps: 100000, cos_psi_margin: 0.01, length_margin: 0.05,
             atol: 1.0e-8, max_step: 0.01}
