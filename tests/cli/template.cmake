# cli tests of template (included by tests/cli/CMakeLists.txt, which defines
# exosim_usage_test, RUN_EXOSIM, EXOSIM_TEST_PYTHON, EXOSIM_EXAMPLES_DIR):
#   cli.template.loads  N = 1, 2, 3 load with validate, eval and run; -o, --force, exit 4

exosim_usage_test(template_help 0 stdout "Usage: exosim template" template --help)
exosim_usage_test(template_stdout 0 stdout "  - name: link3" template --links 3)
exosim_usage_test(template_unwritable 4 stderr "exosim: cannot write '/nonexistent-dir/t.yaml'"
  template -o /nonexistent-dir/t.yaml)
if(DEFINED EXOSIM_TEST_PYTHON AND TARGET exodyn::sim)
  add_test(NAME cli.template.loads
    COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_config_features.py
            $<TARGET_FILE:exosim> template ${CMAKE_CURRENT_BINARY_DIR}/features_work/template
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
