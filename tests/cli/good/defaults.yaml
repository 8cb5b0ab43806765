# Only the required keys: every default shows in the output (docs/config.md).
# Two links, so the second defaults to a child of the first (a chain), both horizontal
# (psi = 0) at rest length, at rest, with no forces, under the default gravity.
links:
  - {mass: 2.0, inertia: 0.01, com_ratio: 0.5, rest_length: 0.4}
  - {mass: 1.0, inertia: 0.02, com_ratio: 0.25, rest_length: 0.6}
