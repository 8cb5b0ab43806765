# cli tests of large models (issue 11; included by tests/cli/CMakeLists.txt): each generates
# its config with check_large.cmake and checks exit code and output, no timing (the figures
# are in docs/config.md, "exosim eval"):
#   cli.large.validate_2000        validate of a 2000-link chain: O(n) check, tree not drawn
#   cli.large.eval_2000            eval of it: "M" null (dense M only up to 100 links)
#   cli.large.eval_mass_matrix     eval --mass-matrix of a 101-link chain prints M
#   cli.large.singular_leaf_1000   a 1000-link chain with a singular leaf pair: exit 2
foreach(case IN ITEMS validate_2000 eval_2000 eval_mass_matrix singular_leaf_1000)
  add_test(NAME cli.large.${case}
    COMMAND ${CMAKE_COMMAND} -DEXOSIM=$<TARGET_FILE:exosim> -DCASE=${case}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/large_work
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_large.cmake)
  set_tests_properties(cli.large.${case} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()
