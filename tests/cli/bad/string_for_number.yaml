# Strings where numbers are expected, with and without quotes.
links:
  - name: rod
    mass: seven
    inertia: "0.01"
    com_ratio: 0.5
    rest_length: 0.5

# What exosim must say (checked by run_exosim.cmake):
# expect: bad/string_for_number.yaml:4:11: links[0].mass: expected a number [kg], found the string 'seven'
# expect: bad/string_for_number.yaml:5:14: links[0].inertia: expected a number [kg m^2], found the string "0.01" (quoted: remove the quotes for a number)
# expect-exit: 2
# expect-lines: 2
