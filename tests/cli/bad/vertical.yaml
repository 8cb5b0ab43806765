# A valid config whose initial state has no answer: the link points straight up
# (psi = pi/2), where the azimuth is undefined and the mass matrix singular.
links:
  - name: rod
    mass: 1.0
    inertia: 0.01
    com_ratio: 0.5
    rest_length: 0.5
    initial: {psi: 1.5707963267948966}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/vertical.yaml:9:20: links[0].initial.psi: psi = 1.5707963267948966 puts link 1 'rod' vertical (cos psi = 6.123233995736766e-17), where its azimuth phi is undefined and the mass matrix is singular; start it away from psi = +-pi/2
# expect-exit: 2
# expect-lines: 1
