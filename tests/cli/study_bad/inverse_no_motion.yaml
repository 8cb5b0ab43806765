# A motion file that cannot be read: exit 4, located at inverse.motion.
config: ../../../examples/gait/leg_swing.yaml
inverse: {motion: no_such_motion.csv}
parameters:
  - path: links[1].mass
    values: [4, 5]

# expect: study_bad/inverse_no_motion.yaml:3:19: inverse.motion: cannot read 'study_bad/no_such_motion.csv': No such file or directory
# expect-lines: 1
# expect-exit: 4
