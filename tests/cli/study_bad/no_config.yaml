# A base config that cannot be read: exit code 4, located at the key that names it.
config: no_such_config.yaml
parameters:
  - path: links[0].mass
    values: [1, 2]

# expect: study_bad/no_config.yaml:2:9: config: cannot read 'study_bad/no_such_config.yaml': No such file or directory
# expect-exit: 4
