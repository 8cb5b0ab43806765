# Five different mistakes: five located messages, exit code 2, nothing on stdout, whether
# the command is eval (this file's test), validate or run (tests/cli/config_features.cmake).
angles: degrees
links:
  - name: thigh
    mass: 7.5
    inertia: -0.145
    com_ratio: 0.433
    rest_lenght: 0.43
  - name: shank
    parent: thihg
    mass: "3.49"
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43
simulation: {t_end: 2.0}

# expect: bad/five_mistakes.yaml:3:9: angles: expected rad or deg, found the string 'degrees'
# expect: bad/five_mistakes.yaml:7:14: links[0].inertia: must be >= 0 [kg m^2], found -0.145
# expect: bad/five_mistakes.yaml:9:5: links[0].rest_lenght: unknown key 'rest_lenght'; did you mean 'rest_length'?
# expect: bad/five_mistakes.yaml:11:13: links[1].parent: unknown link 'thihg'; did you mean 'thigh'? (a parent is 'base' or the name of an earlier link)
# expect: bad/five_mistakes.yaml:12:11: links[1].mass: expected a number [kg], found the string "3.49" (quoted: remove the quotes for a number)
# expect-exit: 2
# expect-lines: 5
