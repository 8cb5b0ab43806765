# cli tests of exosim sweep (issue 15, docs/sweep.md; included by tests/cli/CMakeLists.txt):
#   cli.sweep.<case>     sweep_checks.py (Debian's python3, standard library): the grid,
#                        random and lhs expansions (--dry-run), the metrics against exosim run,
#                        --print-config, --save-trajectories, sharding and --merge, failing
#                        runs, SIGINT and SIGKILL then --resume, the inverse dynamics per run
#                        against exosim inverse
#   cli.sweep.bad.<name> a malformed study (tests/cli/study_bad/*.yaml): the located messages
#                        of its "# expect:" lines, exit 2 (or its expect-exit), nothing on stdout
#   cli.sweep.plot       tools/plot_sweep.py on a study's table (when matplotlib is there)
# Built with exodyn::sim only (exosim sweep runs simulations).
if(NOT TARGET exodyn::sim)
  return()
endif()
file(GLOB sweep_bad_studies CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/study_bad/*.yaml)
foreach(study IN LISTS sweep_bad_studies)
  get_filename_component(name ${study} NAME_WE)
  add_test(NAME cli.sweep.bad.${name}
    COMMAND ${CMAKE_COMMAND} -DEXOSIM=$<TARGET_FILE:exosim> -DEXPECT_FILE=${study}
            -P ${RUN_EXOSIM} -- sweep ${study} -o ${CMAKE_CURRENT_BINARY_DIR}/sweep_work/bad_${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
exosim_usage_test(sweep_help 0 stdout "Usage: exosim sweep" sweep --help)
exosim_usage_test(sweep_shard 2 stderr "--shard: expected K/N with 1 <= K <= N" sweep study/grid.yaml --shard 4/3)
exosim_usage_test(sweep_missing_study 4 stderr "cannot read 'study/no_such.yaml'" sweep study/no_such.yaml)
if(DEFINED EXOSIM_TEST_PYTHON)
  foreach(case IN ITEMS grid random lhs metrics shard failing sigint sigkill resume progress inverse)
    add_test(NAME cli.sweep.${case}
      COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_checks.py $<TARGET_FILE:exosim>
              ${case} ${CMAKE_CURRENT_BINARY_DIR}/sweep_work
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()
  set_tests_properties(cli.sweep.sigint cli.sweep.sigkill PROPERTIES RESOURCE_LOCK exosim_sweep_slow)
  execute_process(COMMAND ${EXOSIM_TEST_PYTHON} -c "import matplotlib"
                  RESULT_VARIABLE sweep_no_matplotlib OUTPUT_QUIET ERROR_QUIET)
  if(sweep_no_matplotlib EQUAL 0)
    add_test(NAME cli.sweep.plot
      COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_checks.py $<TARGET_FILE:exosim>
              plot ${CMAKE_CURRENT_BINARY_DIR}/sweep_work ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/plot_sweep.py)
    set_tests_properties(cli.sweep.plot PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  else()
    message(STATUS "tests/cli: matplotlib missing; cli.sweep.plot is skipped")
  endif()
endif()
