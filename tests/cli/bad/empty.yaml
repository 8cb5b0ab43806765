# Nothing but a comment.

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/empty.yaml:1:1: the config is empty; it needs at least a list of 'links'
# expect-exit: 2
# expect-lines: 1
