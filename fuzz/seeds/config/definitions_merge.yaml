#set links[1].mass=3.5
#set links[2].initial.psi=-1.2
definitions:
  leg: &leg
    mass: 4.0
    inertia: 0.05
    com_ratio: 0.45
    rest_length: 0.8
    stiffness: 2.0e4
    initial: &start {psi: -1.4}
  g: &g [0, 0, -9.81]
gravity: *g
links:
  - {name: thigh, <<: *leg, joint: {type: hip_right, motor: [0, null]}}
  - name: shank
    parent: thigh
    <<: *leg
    mass: 3.0
    length: {mode: rigid}
    joint: {type: knee, motor: {pd: {kp: 50, kd: 2, reference: {sine: {amplitude: 0.3, omega: 2}}}}}
  - name: foot
    parent: shank
    <<: [{mass: 1.0, rest_length: 0.2}, *leg]
    initial: {<<: *start, phi: 0.1}
    length: {mode: prescribed, delta: {sine: {amplitude: 0.01, omega: 5}}}
simulation: {t_end: 1, dt_out: 0.01, method: erk, order: 8, rtol: 1.0e-6}
