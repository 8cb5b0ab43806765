#set links[0].mass=2.5
#set simulation.t_end=1
#set gravity=[0, 0, -1.62]
#set links[1].initial.psi=0.3
links:
  - {name: a, mass: 1, inertia: 0.01, com_ratio: 0.5, rest_length: 0.4, stiffness: 1000}
  - {name: b, parent: a, mass: 1, inertia: 0.01, com_ratio: 0.5, rest_length: 0.4, stiffness: 1000}
