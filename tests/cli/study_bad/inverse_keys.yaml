# The study's inverse: its settings checked as exosim inverse's options, located; an inverse
# metric without an inverse.
config: ../../../examples/gait/leg_swing.yaml
inverse:
  motion: ../../../examples/gait/walk_cycle.csv
  filter_hz: 6
  filter_order: 3
  coordinates: joints
parameters:
  - path: links[1].mass
    values: [4, 5]

# expect: study_bad/inverse_keys.yaml:7:17: inverse.filter_order: must be even, 2..8, found 3
# expect: study_bad/inverse_keys.yaml:8:16: inverse.coordinates: expected absolute or joint, found the string 'joints'; did you mean 'joint'?
# expect-lines: 2
