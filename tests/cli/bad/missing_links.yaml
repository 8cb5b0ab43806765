# No links at all.
gravity: [0, 0, -9.81]

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/missing_links.yaml:2:1: links: missing required key 'links' (the list of links)
# expect-exit: 2
# expect-lines: 1
