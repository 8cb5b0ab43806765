# exosim's tests (added by tests/CMakeLists.txt):
#   cli.example.*  `exosim eval` on each bundled example: the JSON contract, and the
#                  printed numbers checked against each other (check_eval.py)
#   cli.good.*     the same on tests/cli/good/*.yaml, plus the expected values beside them
#   cli.bad.*      one config per kind of error (tests/cli/bad/*.yaml): the messages
#                  stated in the file's "# expect:" lines, exit code 2, nothing on stdout
#   cli.usage.*    exit codes and messages of the command line itself
#   cli.core       unit tests of exosim_core (Catch2)

if(NOT TARGET exosim)
  message(FATAL_ERROR "tests/cli needs the target exosim (src/cli)")
endif()

get_filename_component(EXOSIM_EXAMPLES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../examples" ABSOLUTE)
set(RUN_EXOSIM "${CMAKE_CURRENT_SOURCE_DIR}/run_exosim.cmake")
set(CHECK_EVAL_JSON "${CMAKE_CURRENT_SOURCE_DIR}/check_eval_json.cmake")

# Only Debian's /usr/bin/python3 (and its json module) is used, when present.
set(EXOSIM_TEST_PYTHON /usr/bin/python3)
if(NOT EXISTS ${EXOSIM_TEST_PYTHON})
  message(STATUS "tests/cli: ${EXOSIM_TEST_PYTHON} not found; the cli.*.numbers tests are skipped")
  unset(EXOSIM_TEST_PYTHON)
endif()

# exosim_eval_tests(<prefix> <config> <links> [<expected.json>])
function(exosim_eval_tests prefix config links)
  add_test(NAME ${prefix}.json
    COMMAND ${CMAKE_COMMAND} -DEXOSIM=$<TARGET_FILE:exosim> -DCONFIG=${config} -DLINKS=${links}
            -P ${CHECK_EVAL_JSON})
  if(DEFINED EXOSIM_TEST_PYTHON)
    add_test(NAME ${prefix}.numbers
      COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_eval.py
              $<TARGET_FILE:exosim> ${config} ${ARGN})
  endif()
endfunction()

exosim_eval_tests(cli.example.one_link ${EXOSIM_EXAMPLES_DIR}/one_link.yaml 1)
exosim_eval_tests(cli.example.three_link ${EXOSIM_EXAMPLES_DIR}/three_link.yaml 3)
exosim_eval_tests(cli.good.tree_state ${CMAKE_CURRENT_SOURCE_DIR}/good/tree_state.yaml 3
                  ${CMAKE_CURRENT_SOURCE_DIR}/good/tree_state.expect.json)
exosim_eval_tests(cli.good.defaults ${CMAKE_CURRENT_SOURCE_DIR}/good/defaults.yaml 2
                  ${CMAKE_CURRENT_SOURCE_DIR}/good/defaults.expect.json)

# Bad configs: run from this directory so that messages start with "bad/<name>.yaml:".
file(GLOB bad_configs CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/bad/*.yaml)
foreach(config IN LISTS bad_configs)
  get_filename_component(name ${config} NAME_WE)
  add_test(NAME cli.bad.${name}
    COMMAND ${CMAKE_COMMAND} -DEXOSIM=$<TARGET_FILE:exosim> -DEXPECT_FILE=${config}
            -P ${RUN_EXOSIM} -- eval ${config}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()

# exosim_usage_test(<name> <exit> <stdout|stderr|-> <text> ARGS...)
# checks the exit code and that <text> occurs in the named stream ("-": no text check).
function(exosim_usage_test name exit stream text)
  set(defs -DEXOSIM=$<TARGET_FILE:exosim> -DEXPECT_EXIT=${exit})
  if(stream STREQUAL "stdout")
    list(APPEND defs "-DEXPECT_STDOUT=${text}")
  elseif(stream STREQUAL "stderr")
    list(APPEND defs "-DEXPECT_STDERR=${text}")
  endif()
  add_test(NAME cli.usage.${name}
    COMMAND ${CMAKE_COMMAND} ${defs} ${EXOSIM_USAGE_DEFS} -P ${RUN_EXOSIM} -- ${ARGN}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

exosim_usage_test(missing_file 4 stderr
  "exosim: cannot read 'bad/no_such_file.yaml': No such file or directory"
  eval bad/no_such_file.yaml)
exosim_usage_test(directory 4 stderr "exosim: cannot read 'bad': Is a directory" eval bad)
exosim_usage_test(no_subcommand 2 stderr "A subcommand is required")
exosim_usage_test(unknown_subcommand 2 stderr "exosim: unknown subcommand 'evl'" evl x.yaml)
exosim_usage_test(missing_config 2 stderr "CONFIG is required" eval)
exosim_usage_test(extra_argument 2 stderr "not expected" eval good/defaults.yaml extra.yaml)
exosim_usage_test(unknown_option 2 stderr "--frobnicate" eval --frobnicate good/defaults.yaml)
exosim_usage_test(help 0 stdout "Exit codes:" --help)
exosim_usage_test(eval_help 0 stdout "Usage: exosim eval" eval --help)
exosim_usage_test(version 0 stdout "exodyn " --version)
exosim_usage_test(version_eigen 0 stdout "Eigen " --version)
set(EXOSIM_USAGE_DEFS "-DSTDIN=${CMAKE_CURRENT_SOURCE_DIR}/good/defaults.yaml")
exosim_usage_test(stdin 0 stdout "\"n\": 2" eval -)
set(EXOSIM_USAGE_DEFS "-DSTDIN=${CMAKE_CURRENT_SOURCE_DIR}/bad/out_of_range.yaml")
exosim_usage_test(stdin_bad 2 stderr "<stdin>:4:11: links[0].mass: must be > 0 [kg], found -1" eval -)
if(EXISTS /dev/full)
  set(EXOSIM_USAGE_DEFS "-DSTDOUT_FILE=/dev/full")
  exosim_usage_test(stdout_full 4 stderr "exosim: cannot write to standard output"
    eval good/defaults.yaml)
endif()
unset(EXOSIM_USAGE_DEFS)

# Unit tests of exosim_core.
if(NOT TARGET Catch2::Catch2)
  find_package(Catch2 2 REQUIRED)
endif()
add_executable(exosim_core_tests test_core.cpp)
target_link_libraries(exosim_core_tests PRIVATE exosim_core Catch2::Catch2)
set_target_properties(exosim_core_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.core COMMAND exosim_core_tests)

# A hang (a parser loop) must fail, not block the suite.
get_property(exosim_cli_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${exosim_cli_tests} PROPERTIES TIMEOUT 60 LABELS cli)
