# A Latin hypercube without its sample count, and a negative seed.
config: ../../../examples/one_link.yaml
parameters:
  - path: links[0].mass
    distribution: {type: uniform, low: 1, high: 2}
design: {type: lhs, seed: -1}

# expect: study_bad/samples.yaml:6:9: design.samples: missing required key 'samples' (the number of runs of a lhs design)
# expect: study_bad/samples.yaml:6:27: design.seed: must be >= 0, found -1
