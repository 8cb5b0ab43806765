# The inverse dynamics of a motion file with a bad cell: the motion file's located message.
config: ../../../examples/gait/leg_swing.yaml
inverse: {motion: bad_motion.csv, angles: deg}
parameters:
  - path: links[1].mass
    values: [4, 5]

# expect: PLACEHOLDER
# expect-lines: 1
