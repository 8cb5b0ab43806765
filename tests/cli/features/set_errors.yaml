# A config with one mistake of its own, loaded with --set overrides that have mistakes too
# (tests/cli/config_features.cmake, cli.set.errors): every message is reported together,
# the config's first, then each --set's in order, located in the argument
# (docs/config.md, "Overrides (--set)").
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
    stiffness: -1
  - name: shank
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43

# The command line: eval features/set_errors.yaml --set links[0].mass=-1
#   --set links[7].mass=1 --set links[1].mas=2 --set simulaton.t_end=2 --set links[0]
#   --set links.0=1 --set links[0].initial.psi=[1] --set links[1].mass.x=1
# expect: features/set_errors.yaml:11:16: links[0].stiffness: must be >= 0 [N/m], found -1
# expect: <--set 1>:1:15: links[0].mass: must be > 0 [kg], found -1
# expect: <--set 2>:1:1: links[7]: the config has 2 links (indexes 0..1); --set changes items, it does not add them
# expect: <--set 3>:1:1: links[1].mas: unknown key 'mas'; did you mean 'mass'?
# expect: <--set 4>:1:1: simulaton: unknown key 'simulaton'; did you mean 'simulation'?
# expect: <--set 5>:1:1: expected KEY.PATH=VALUE such as links[0].mass=2.5, found 'links[0]' (no '=')
# expect: <--set 6>:1:1: bad key path: '0' is not a plain key
# expect: <--set 7>:1:22: links[0].initial.psi: expected a number [rad], found a sequence of 1 item
# expect: <--set 8>:1:1: links[1].mass: expected a map (to set its key 'x'), found the number 3.49
# expect-lines: 9
# expect-also-in: <--set 1>
# expect-also-in: <--set 2>
# expect-also-in: <--set 3>
# expect-also-in: <--set 4>
# expect-also-in: <--set 5>
# expect-also-in: <--set 6>
# expect-also-in: <--set 7>
# expect-also-in: <--set 8>
