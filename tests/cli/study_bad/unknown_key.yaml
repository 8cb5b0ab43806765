# A misspelt key and a missing one.
config: ../../../examples/one_link.yaml
paramters:
  - path: links[0].mass
    values: [1, 2]
desing: grid

# expect: study_bad/unknown_key.yaml:3:1: paramters: unknown key 'paramters'; did you mean 'parameters'?
# expect: study_bad/unknown_key.yaml:6:1: desing: unknown key 'desing'; did you mean 'design'?
# expect-lines: 2
