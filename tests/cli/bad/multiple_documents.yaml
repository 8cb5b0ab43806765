# One config per file.
links:
  - {mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}
---
links:
  - {mass: 2.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/multiple_documents.yaml:4:1: the file holds more than one YAML document; a config is one (remove the '---' separators)
# expect-exit: 2
# expect-lines: 1
