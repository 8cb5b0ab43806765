# A parameter whose key path does not fit the config.
config: ../../../examples/one_link.yaml
parameters:
  - path: links[0].mas
    values: [1, 2]
  - path: links[3].mass
    values: [1, 2]

# expect: study_bad/bad_path.yaml:4:5: parameters[0]: with links[0].mas = 1 (its first value) the config is refused: links[0].mas: unknown key 'mas'; did you mean 'mass'?
# expect: study_bad/bad_path.yaml:6:5: parameters[1]: with links[3].mass = 1 (its first value) the config is refused: links[3]: the config has 1 link (indexes 0..0); --set changes items, it does not add them
