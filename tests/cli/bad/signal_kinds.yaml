# Signals of the wrong kind or shape: a misspelt kind, a PD motor on an axial force,
# two kinds at once, an empty map, a string, a sine without omega, a negative gain, a PD
# reference that is itself a PD motor.
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
    force:
      phi: {sin: {amplitude: 1.0, omega: 2.0}}
      psi: {pd: {kp: -5.0, kd: 1.0, reference: {pd: {kp: 1.0, reference: 0.0}}}}
      axial: {pd: {kp: 100.0, reference: 0.0}}
  - name: shank
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43
    force:
      phi: {sine: {amplitude: 1.0, omega: 2.0}, table: {file: x.csv}}
      psi: {}
      axial: sinusoidal
  - name: foot
    mass: 1.09
    inertia: 0.0098
    com_ratio: 0.5
    rest_length: 0.2
    force:
      phi: {sine: {amplitude: 1.0, omgea: 2.0}}
      psi: {sine: {amplitude: .nan, omega: 2.0}}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/signal_kinds.yaml:11:13: links[0].force.phi.sin: unknown key 'sin'; did you mean 'sine'?
# expect: bad/signal_kinds.yaml:12:22: links[0].force.psi.pd.kp: must be >= 0 [N m/rad], found -5.0
# expect: bad/signal_kinds.yaml:12:49: links[0].force.psi.pd.reference.pd: a PD motor's reference is a number, sine or table, not another PD motor
# expect: bad/signal_kinds.yaml:13:15: links[0].force.axial.pd: a PD motor drives an angle: only the torques force.phi and force.psi can be one; this signal is a number, sine or table
# expect: bad/signal_kinds.yaml:20:49: links[1].force.phi.table: a signal has one kind: 'sine' and 'table' are both given
# expect: bad/signal_kinds.yaml:21:12: links[1].force.psi: expected a number [N m] or a map {sine: {...}}, {table: {...}} or {pd: {...}}, found an empty map
# expect: bad/signal_kinds.yaml:22:14: links[1].force.axial: expected a number [N] or a map {sine: {...}}, {table: {...}}, found the string 'sinusoidal'
# expect: bad/signal_kinds.yaml:29:36: links[2].force.phi.sine.omgea: unknown key 'omgea'; did you mean 'omega'?
# expect: bad/signal_kinds.yaml:30:31: links[2].force.psi.sine.amplitude: must be a finite number, found .nan
# expect-lines: 9
