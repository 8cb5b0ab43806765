# The robustness suite (issue #11; included at the end of tests/cli/CMakeLists.txt): exosim
# at the edges, each case of check_robust.py one test robust.CASE with the label `robust`
# (ctest -L robust; about 30 s in all on 2 busy cores). Each asserts exit code, message and
# files (nothing half-written, an old file intact, no temporary left). robust.codes_by_cause
# (check_exit_codes.py): every exit code of every subcommand by its causes, and a SIGINT or
# SIGTERM in each.
if(DEFINED EXOSIM_TEST_PYTHON)
  set(robust_cases exit_codes table_unreadable top_level utf8_key config_cap binary out_of_memory
                   large sigint_loading sigint_writing warnings template_prescribed)
  if(TARGET exodyn::sim)
    list(APPEND robust_cases vertical huge_output sto_two_sigints sto_streamed xfsz)
  endif()
  foreach(case IN LISTS robust_cases)
    add_test(NAME robust.${case}
      COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_robust.py $<TARGET_FILE:exosim>
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/robust_work/${case} ${case})
    set_tests_properties(robust.${case} PROPERTIES LABELS robust TIMEOUT 120 SKIP_RETURN_CODE 77)
  endforeach()
  # Every exit code of every subcommand by its cause, and SIGINT/SIGTERM in each
  # (check_exit_codes.py; about 10 s). Its inputs of inverse and animate are run outputs.
  if(TARGET exodyn::sim)
    add_test(NAME robust.codes_by_cause
      COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_exit_codes.py $<TARGET_FILE:exosim>
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/robust_work/codes_by_cause)
    set_tests_properties(robust.codes_by_cause PROPERTIES LABELS robust TIMEOUT 180)
  endif()
endif()
