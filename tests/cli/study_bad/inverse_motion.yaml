# The inverse dynamics of a motion file with a bad cell: the motion file's located message.
config: ../../../examples/gait/leg_swing.yaml
inverse: {motion: bad_motion.csv, angles: deg}
parameters:
  - path: links[1].mass
    values: [4, 5]

# expect: study_bad/bad_motion.csv:3:8: column 'theta1_2': expected a finite number, found 'oops'
# expect-also-in: study_bad/bad_motion.csv
# expect-lines: 1
