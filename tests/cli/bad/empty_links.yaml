# A model needs at least one link.
links: []

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/empty_links.yaml:2:8: links: the model has no links
# expect-exit: 2
# expect-lines: 1
