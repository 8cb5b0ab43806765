# The file must be a map of top-level keys, not a list of links.
- {mass: 1.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.5}

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/root_not_map.yaml:2:1: .: expected a map of top-level keys (schema_version, angles, gravity, chart, links, external_forces, simulation, definitions), found a sequence of 1 item
# expect-exit: 2
# expect-lines: 1
