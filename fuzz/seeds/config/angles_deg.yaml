angles: deg
links:
  - name: a
    mass: 1
    inertia: 0.01
    com_ratio: 0.5
    rest_length: 0.4
    initial: {phi: 30, psi: -20, phi_rate: 10}
    force:
      phi: {pd: {kp: 5, kd: 0.5, reference: {sine: {offset: 10, amplitude: 5, omega: 2, phase: 45}}}}
