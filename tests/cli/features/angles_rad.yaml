# The radian twin of angles_deg.yaml (docs/config.md, "Angles in degrees"): the same
# system, each angle the double nearest to the degree value times pi/180.
gravity: [-9.81, 0, 0]
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
    stiffness: 1.0e5
    damping: 50
    initial: {phi: 2.6179938779914944, psi: 0.17453292519943295, phi_rate: 0.5235987755982988, psi_rate: -0.3490658503988659}
    force:
      phi: {pd: {kp: 400, kd: 40, reference: {sine: {offset: 3.141592653589793, amplitude: 0.3490658503988659, omega: 5.236, phase: 0.7853981633974483}}}}
      psi: {pd: {kp: 400, kd: 40, reference: 0.13962634015954636}}
  - name: shank
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43
    length: {mode: prescribed, delta: {sine: {amplitude: 0.01, omega: 5.236, phase: -0.5235987755982988}}}
    initial: {phi: 2.792526803190927, psi: -0.08726646259971647}
    force:
      phi: {sine: {offset: 1.0, amplitude: 2.0, omega: 3.0, phase: 1.5707963267948966}}
      psi: {pd: {kp: 150, kd: 10, reference: {table: {file: reference_rad.csv, interpolation: cubic}}}}
simulation: {t_end: 1.0, dt_out: 0.01}
