# A stray comma at the top level (yaml-cpp 0.7 would loop forever on it: exosim must not).
,
links: []

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/stray_comma.yaml:2:1: syntax error: unexpected text
# expect-exit: 2
# expect-lines: 1
