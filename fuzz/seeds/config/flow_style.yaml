{links: [{name: a, mass: 2, rest_length: 0.3, stiffness: 1e3, initial: {psi: -1}}, {parent: a, mass: 1}]}
