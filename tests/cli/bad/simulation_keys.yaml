# Mistakes in the simulation block: a misspelt key, out-of-range numbers, a misspelt
# method, a string, a step budget that is not a whole number, an atol list of the wrong
# size.
links:
  - mass: 1.0
    inertia: 0.02
    com_ratio: 0.5
    rest_length: 0.5
simulation:
  t_edn: 2.0
  dt_out: "0.01"
  method: bfd
  rtol: -1.0e-8
  atol: [1.0e-10, 1.0e-10]
  max_step: -1
  max_steps: 1.5
  cos_psi_margin: 1.5
  length_margin: .inf

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/simulation_keys.yaml:10:3: simulation.t_edn: unknown key 't_edn'; did you mean 't_end'?
# expect: bad/simulation_keys.yaml:11:11: simulation.dt_out: expected a number [s], found the string "0.01" (quoted: remove the quotes for a number)
# expect: bad/simulation_keys.yaml:12:11: simulation.method: expected bdf, adams, erk or auto, found the string 'bfd'; did you mean 'bdf'?
# expect: bad/simulation_keys.yaml:13:9: simulation.rtol: must be > 0, found -1.0e-8
# expect: bad/simulation_keys.yaml:14:9: simulation.atol: expected 6 entries, one per state component (phi_1, psi_1, l_1, dphi_1, dpsi_1, dl_1), found 2
# expect: bad/simulation_keys.yaml:15:13: simulation.max_step: must be >= 0 [s], found -1
# expect: bad/simulation_keys.yaml:16:14: simulation.max_steps: must be a whole number >= 1, found 1.5
# expect: bad/simulation_keys.yaml:17:19: simulation.cos_psi_margin: must be in [0, 1), found 1.5
# expect: bad/simulation_keys.yaml:18:18: simulation.length_margin: must be a finite number, found .inf
# expect-lines: 9
