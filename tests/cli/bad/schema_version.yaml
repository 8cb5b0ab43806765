# A schema version this exosim does not read.
schema_version: 2
links:
  - {mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/schema_version.yaml:2:17: schema_version: unsupported schema_version 2; this exosim reads schema_version 1
# expect-exit: 2
# expect-lines: 1
