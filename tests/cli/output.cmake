# cli tests of output (included by tests/cli/CMakeLists.txt, which defines exosim_usage_test, RUN_EXOSIM, EXOSIM_TEST_PYTHON, EXOSIM_EXAMPLES_DIR).
#
# The trajectory formats of `exosim run` and its exit codes (docs/config.md, "exosim run"):
#   cli.run.sto.<example>      the .sto file parsed strictly by OpenSim's documented rules,
#                              its values the CSV's (check_sto.py)
#   cli.run.formats.<config>   each format deterministic, on stdout as in a file, chosen by
#                              the extension or --format; JSON Lines = CSV (check_formats.py)
#   cli.run.io.<case>.<fmt>    failures (exit 3) and unwritable outputs (exit 4) in every
#                              format, rows kept, no partial file; SIGINT during a blocked
#                              write to a pipe (check_run_io.py)
#   cli.run.signal.<sig>.<fmt> SIGINT (130) and SIGTERM (143) in every format (check_signal.py)
#   cli.run.progress           the progress line on a terminal, --quiet (check_progress.py)
#   cli.run.many_errors        a config with many errors at once: all reported, exit 2
#   cli.usage.run_*            --format, extensions, --quiet on the command line

if(NOT TARGET exodyn::sim)
  return()
endif()

exosim_usage_test(run_format_unknown 2 stderr "--format: xml not in {csv,jsonl,sto}"
  run good/defaults.yaml --format xml)
exosim_usage_test(run_extension_unknown 2 stderr
  "exosim: cannot tell the output format from the extension '.json' of 'x.json'"
  run run/singular.yaml -o x.json)
exosim_usage_test(run_help_format 0 stdout "--format" run --help)
exosim_usage_test(run_help_quiet 0 stdout "--quiet" run --help)
set(EXOSIM_USAGE_DEFS "-DSTDIN=${EXOSIM_EXAMPLES_DIR}/one_link.yaml")
exosim_usage_test(run_stdout_jsonl 0 stdout "{\"t\":0,\"phi_1\":0,\"psi_1\":-1," run - --format jsonl)
exosim_usage_test(run_stdout_sto 0 stdout "nRows=2501"
  run - -f sto -q)
unset(EXOSIM_USAGE_DEFS)

# Every error of a bad config at once, from `run` as from `eval` (exit 2, nothing written).
add_test(NAME cli.run.many_errors
  COMMAND ${CMAKE_COMMAND} -DEXOSIM=$<TARGET_FILE:exosim> -DEXPECT_FILE=bad/many_errors.yaml
          -P ${RUN_EXOSIM} -- run bad/many_errors.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/run_work/many_errors.sto
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})

if(NOT DEFINED EXOSIM_TEST_PYTHON)
  return()
endif()
set(output_work ${CMAKE_CURRENT_BINARY_DIR}/run_work/output)

foreach(example IN ITEMS one_link:1 three_link:3 two_legs:6)
  string(REPLACE ":" ";" example ${example})
  list(GET example 0 name)
  list(GET example 1 links)
  add_test(NAME cli.run.sto.${name}
    COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_sto.py $<TARGET_FILE:exosim>
            ${EXOSIM_EXAMPLES_DIR}/${name}.yaml --links ${links} ${output_work}/sto_${name})
endforeach()

add_test(NAME cli.run.formats.three_link
  COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_formats.py $<TARGET_FILE:exosim>
          ${EXOSIM_EXAMPLES_DIR}/three_link.yaml ${output_work}/formats_three_link)
add_test(NAME cli.run.formats.table_run
  COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_formats.py $<TARGET_FILE:exosim>
          good/table_run.yaml ${output_work}/formats_table_run
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})

# The CSV cases of check_run_io.py are cli.run.<case> (CMakeLists.txt); here the other
# formats, and the cases added with them for every format.
foreach(case IN ITEMS singular budget unwritable summary_unwritable directory dev_full stdout_full
                      file_too_large blocked_pipe dev_null bad_config replace)
  if(case MATCHES "^(dev_full|stdout_full)$" AND NOT EXISTS /dev/full)
    continue()
  endif()
  set(formats jsonl sto)
  if(case MATCHES "^(stdout_full|file_too_large)$")
    list(APPEND formats csv)
  elseif(case STREQUAL "blocked_pipe")  # a .sto is written at the end, never blocked mid-run
    set(formats csv jsonl)
  endif()
  foreach(format IN LISTS formats)
    add_test(NAME cli.run.io.${case}.${format}
      COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_run_io.py $<TARGET_FILE:exosim>
              ${case}.${format} ${output_work}/io_${case}_${format}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()
endforeach()

foreach(sig IN ITEMS INT TERM)
  foreach(format IN ITEMS csv jsonl sto)
    add_test(NAME cli.run.signal.${sig}.${format}
      COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_signal.py $<TARGET_FILE:exosim>
              run/long.yaml ${sig} ${format} ${output_work}/signal_${sig}_${format}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()
endforeach()

add_test(NAME cli.run.progress
  COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_progress.py $<TARGET_FILE:exosim>
          ${output_work}/progress
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cli.run.progress PROPERTIES SKIP_RETURN_CODE 77)  # no pseudo-terminal
