# cli tests of validate (included by tests/cli/CMakeLists.txt, which defines
# exosim_usage_test, RUN_EXOSIM, EXOSIM_TEST_PYTHON, EXOSIM_EXAMPLES_DIR):
#   cli.validate.summary      the examples' summaries (the trees drawn), exit codes 0/2/4
#   cli.validate.frequencies  axial natural frequencies against hand formulas

exosim_usage_test(validate_help 0 stdout "Usage: exosim validate" validate --help)
exosim_usage_test(validate_ok 0 stdout "good/defaults.yaml: valid (schema_version 1), 2 links"
  validate good/defaults.yaml)
exosim_usage_test(validate_json 0 stdout "\"state\": [\"phi_1\", \"phi_2\", \"psi_1\", \"psi_2\", \"l_1\", \"l_2\""
  validate good/defaults.yaml --format json)
exosim_usage_test(validate_bad 2 stderr "bad/out_of_range.yaml:4:11: links[0].mass: must be > 0 [kg], found -1"
  validate bad/out_of_range.yaml)
exosim_usage_test(validate_missing 4 stderr "exosim: cannot read 'bad/no_such_file.yaml'"
  validate bad/no_such_file.yaml)
exosim_usage_test(validate_format 2 stderr "--format" validate good/defaults.yaml --format xml)
exosim_usage_test(validate_print_config 0 stdout "angles: rad" validate good/defaults.yaml --print-config)
if(DEFINED EXOSIM_TEST_PYTHON)
  foreach(case IN ITEMS summary frequencies)
    add_test(NAME cli.validate.${case}
      COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_config_features.py
              $<TARGET_FILE:exosim> ${case} ${CMAKE_CURRENT_BINARY_DIR}/features_work/${case}
              ${EXOSIM_EXAMPLES_DIR}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()
endif()
