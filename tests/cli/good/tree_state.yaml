# A tree (a pelvis with two legs) with every key given, a non-default gravity vector,
# and distinct values everywhere: check_eval.py compares the printed q, qd, Q with
# tree_state.expect.json, and the energies with values computed independently from the
# model's definition (docs/model.md §1) when that file was written.
schema_version: 1
gravity: [0.5, -0.3, -9.7]
links:
  - name: pelvis
    parent: base
    mass: 10.0
    inertia: 0.08
    com_ratio: 0.6
    rest_length: 0.2
    stiffness: 2.0e4
    damping: 3.0
    initial: {phi: 0.3, psi: 0.9, length: 0.21, phi_rate: 0.4, psi_rate: -0.2, length_rate: 0.01}
    force: {phi: 1.5, psi: -2.5, axial: 30.0}
  - name: left
    parent: pelvis
    mass: 4.0
    inertia: 0.05
    com_ratio: 0.45
    rest_length: 0.8
    stiffness: 5.0e4
    damping: 1.0
    initial: {phi: 1.1, psi: -1.1, length: 0.79, phi_rate: -0.3, psi_rate: 0.7, length_rate: -0.02}
    force: {phi: 0.25, psi: 4.0, axial: -10.0}
  - name: right
    parent: pelvis
    mass: 3.5
    inertia: 0.04
    com_ratio: 0.4
    rest_length: 0.75
    stiffness: 4.0e4
    damping: 2.0
    initial: {phi: -0.7, psi: -1.3, length: 0.76, phi_rate: 0.2, psi_rate: -0.5, length_rate: 0.03}
    force: {phi: -0.75, psi: 3.0, axial: 12.5}
