# angles_rad.yaml in degrees (docs/config.md, "Angles in degrees"): the initial angles
# [deg] and rates [deg/s], PD references [deg] (a number, a sine's offset and amplitude, a
# table's values) and every sine's phase [deg]. omega stays in rad/s, the PD gains in
# N m/rad and N m s/rad, torques in N m, delta in m.
angles: deg
gravity: [-9.81, 0, 0]
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
    stiffness: 1.0e5
    damping: 50
    initial: {phi: 150, psi: 10, phi_rate: 30, psi_rate: -20}
    force:
      phi: {pd: {kp: 400, kd: 40, reference: {sine: {offset: 180, amplitude: 20, omega: 5.236, phase: 45}}}}
      psi: {pd: {kp: 400, kd: 40, reference: 8}}
  - name: shank
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43
    length: {mode: prescribed, delta: {sine: {amplitude: 0.01, omega: 5.236, phase: -30}}}
    initial: {phi: 160, psi: -5}
    force:
      phi: {sine: {offset: 1.0, amplitude: 2.0, omega: 3.0, phase: 90}}
      psi: {pd: {kp: 150, kd: 10, reference: {table: {file: reference_deg.csv, interpolation: cubic}}}}
simulation: {t_end: 1.0, dt_out: 0.01}
