links:
  - {mass: 1, inertia: 0.02, com_ratio: 0.5, rest_length: 0.5}
simÿx: 1
