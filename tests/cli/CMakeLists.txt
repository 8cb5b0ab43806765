# exosim's tests (added by tests/CMakeLists.txt):
#   cli.example.*  `exosim eval` on each bundled example: the JSON contract, and the
#                  printed numbers checked against each other (check_eval.py)
#   cli.good.*     the same on tests/cli/good/*.yaml, plus the expected values beside them
#   cli.bad.*      one config per kind of error (tests/cli/bad/*.yaml): the messages
#                  stated in the file's "# expect:" lines, exit code 2, nothing on stdout
#                  (run with `eval`, or with the command named by a "# command:" line)
#   cli.usage.*    exit codes and messages of the command line itself
#   cli.run.*      `exosim run` (when exosim has it, i.e. with exodyn::sim): each example
#                  and a table-driven config against the CSV/summary contract
#                  (check_run.py), failures and output files (check_run_io.py), SIGINT
#                  (sigint.sh), tools/plot.py on a run (cli.run.plot; .jsonl, .sto:
#                  cli.run.plot.jsonl, cli.run.plot.sto)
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
exosim_eval_tests(cli.example.two_legs ${EXOSIM_EXAMPLES_DIR}/two_legs.yaml 6)
exosim_eval_tests(cli.good.table_run ${CMAKE_CURRENT_SOURCE_DIR}/good/table_run.yaml 2)
exosim_eval_tests(cli.good.tree_state ${CMAKE_CURRENT_SOURCE_DIR}/good/tree_state.yaml 3
                  ${CMAKE_CURRENT_SOURCE_DIR}/good/tree_state.expect.json)
exosim_eval_tests(cli.good.defaults ${CMAKE_CURRENT_SOURCE_DIR}/good/defaults.yaml 2
                  ${CMAKE_CURRENT_SOURCE_DIR}/good/defaults.expect.json)
# tree_state.yaml written with anchors and merge keys: the same numbers.
exosim_eval_tests(cli.good.tree_state_merged ${CMAKE_CURRENT_SOURCE_DIR}/good/tree_state_merged.yaml 3
                  ${CMAKE_CURRENT_SOURCE_DIR}/good/tree_state.expect.json)

# Bad configs: run from this directory so that messages start with "bad/<name>.yaml:".
file(GLOB bad_configs CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/bad/*.yaml)
foreach(config IN LISTS bad_configs)
  get_filename_component(name ${config} NAME_WE)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${config} command_line REGEX "^# command: [a-z]+$")
  set(command eval)
  if(command_line MATCHES "^# command: ([a-z]+)$")
    set(command ${CMAKE_MATCH_1})
  endif()
  if(command STREQUAL "run" AND NOT TARGET exodyn::sim)
    continue()
  endif()
  add_test(NAME cli.bad.${name}
    COMMAND ${CMAKE_COMMAND} -DEXOSIM=$<TARGET_FILE:exosim> -DEXPECT_FILE=${config}
            -P ${RUN_EXOSIM} -- ${command} ${config}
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

# ---- exosim run (built when exodyn::sim is) ---------------------------------------------
if(TARGET exodyn::sim)
  exosim_usage_test(run_help 0 stdout "Usage: exosim run" run --help)
  exosim_usage_test(version_sundials 0 stdout "SUNDIALS 6." --version)
  exosim_usage_test(help_lists_run 0 stdout "run" --help)
  exosim_usage_test(run_missing_config 2 stderr "CONFIG is required" run)
  exosim_usage_test(run_missing_file 4 stderr
    "exosim: cannot read 'bad/no_such_file.yaml': No such file or directory" run bad/no_such_file.yaml)
  exosim_usage_test(run_sensitivity_bad_key 2 stderr
    "one_link.yaml: --sensitivity links[3].mass: the config has 1 link (links[0])"
    run ${EXOSIM_EXAMPLES_DIR}/one_link.yaml -o /dev/null --sensitivity links[3].mass)
  exosim_usage_test(run_sensitivity_not_sine 2 stderr
    "--sensitivity: sensitivity parameter 'links[0].force.phi.sine.amplitude': the signal is not a sine"
    run ${EXOSIM_EXAMPLES_DIR}/one_link.yaml -o /dev/null --sensitivity links[0].force.phi.sine.amplitude)
  exosim_usage_test(run_sensitivity_method 2 stderr
    "--sensitivity needs CVODES (simulation.method bdf, adams or auto); erk (ARKODE) has no forward sensitivities: use method bdf"
    run ${EXOSIM_EXAMPLES_DIR}/one_link.yaml -o /dev/null --set simulation.method=erk --sensitivity links[0].mass)
  exosim_usage_test(run_sensitivity_table 2 stderr
    "--sensitivity external_forces[0].force[0].table.scale: a table's values are inputs of the run, not parameters of a sensitivity run"
    run ${EXOSIM_EXAMPLES_DIR}/gait/stance_grf.yaml -o /dev/null --set simulation.t_end=0.1 --sensitivity external_forces[0].force[0].table.scale)
  exosim_usage_test(run_sensitivity_no_motor 2 stderr
    "--sensitivity: sensitivity parameter 'links[0].joint.motor[1].sine.amplitude': the link's joint has no motor on that axis"
    run ${EXOSIM_EXAMPLES_DIR}/gait/leg_swing.yaml -o /dev/null --set simulation.t_end=0.1 --sensitivity links[0].joint.motor[1].sine.amplitude)
  exosim_usage_test(run_sensitivity_hinge 2 stderr
    "--sensitivity links[1].joint.motor[0].pd.kp: the link's joint is a hinge: its one motor is joint.motor, not a list"
    run ${EXOSIM_EXAMPLES_DIR}/gait/leg_swing.yaml -o /dev/null --set simulation.t_end=0.1 --sensitivity links[1].joint.motor[0].pd.kp)
  exosim_usage_test(run_bad_config 2 stderr "bad/out_of_range.yaml:4:11: links[0].mass: must be > 0"
    run bad/out_of_range.yaml -o /dev/null)
  set(EXOSIM_USAGE_DEFS "-DSTDIN=${EXOSIM_EXAMPLES_DIR}/three_link.yaml")
  exosim_usage_test(run_stdin 0 stdout "t,phi_1,phi_2,phi_3,psi_1" run -)
  unset(EXOSIM_USAGE_DEFS)
  if(EXISTS /dev/full)
    set(EXOSIM_USAGE_DEFS "-DSTDOUT_FILE=/dev/full")
    exosim_usage_test(run_stdout_full 4 stderr "exosim: cannot write standard output"
      run ${EXOSIM_EXAMPLES_DIR}/one_link.yaml)
    unset(EXOSIM_USAGE_DEFS)
  endif()

  if(DEFINED EXOSIM_TEST_PYTHON)
    set(CHECK_RUN ${CMAKE_CURRENT_SOURCE_DIR}/check_run.py)
    set(RUN_WORK ${CMAKE_CURRENT_BINARY_DIR}/run_work)
    # cli.run.<name>: the CSV and summary contract; --prescribed checks l = l0 + A sin(w t + p).
    add_test(NAME cli.run.one_link
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_RUN} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/one_link.yaml
              --links 1 --parents 0 --actuators Fa_1 --t-end 5 --dt 0.002 --workdir ${RUN_WORK}/one_link)
    add_test(NAME cli.run.three_link
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_RUN} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/three_link.yaml
              --links 3 --parents 0,1,2 --actuators M_phi_1,Fa_2,M_phi_3,M_psi_3 --t-end 3 --dt 0.005
              --chart 0,0,1,1,0,0,0,1,0 --workdir ${RUN_WORK}/three_link)
    add_test(NAME cli.run.two_legs
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_RUN} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/two_legs.yaml
              --links 6 --parents 0,1,2,0,4,5
              --actuators M_phi_1,M_psi_1,M_phi_2,M_psi_2,F_2,M_phi_3,M_psi_3,M_phi_4,M_psi_4,M_phi_5,M_psi_5,F_5,M_phi_6,M_psi_6
              --t-end 4 --dt 0.01
              --prescribed 2:0.43:0.01:5.236:-0.6 --prescribed 5:0.43:0.01:5.236:2.541593
              --chart 0,0,1,1,0,0,0,1,0
              --workdir ${RUN_WORK}/two_legs)
    add_test(NAME cli.run.tables
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_RUN} $<TARGET_FILE:exosim> good/table_run.yaml
              --links 2 --parents 0,1 --actuators M_phi_1,F_2 --t-end 2 --dt 0.01
              --table-column M_phi_1=good/tables/torque.csv --table-column l_2=good/tables/delta.csv:0.4
              --workdir ${RUN_WORK}/tables
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    # cli.sensitivity.<example>: exosim run --sensitivity against central differences of
    # two exosim runs (check_sensitivity.py; docs/config.md, "Sensitivities").
    set(CHECK_SENS ${CMAKE_CURRENT_SOURCE_DIR}/check_sensitivity.py)
    add_test(NAME cli.sensitivity.one_link
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_SENS} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/one_link.yaml
              --key links[0].stiffness --key links[0].force.axial.sine.omega --key links[0].initial.psi
              --t-end 0.5 --workdir ${RUN_WORK}/sens_one_link)
    add_test(NAME cli.sensitivity.three_link
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_SENS} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/three_link.yaml
              --key links[0].force.phi.sine.amplitude --key links[2].force.phi.pd.kp --key links[1].damping
              --t-end 0.5 --workdir ${RUN_WORK}/sens_three_link)
    add_test(NAME cli.sensitivity.two_legs
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_SENS} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/two_legs.yaml
              --key links[0].stiffness --key links[1].length.delta.sine.amplitude
              --key links[0].force.phi.pd.reference.sine.phase
              --t-end 0.5 --workdir ${RUN_WORK}/sens_two_legs)
    # The gait examples, with joint motors set on them (their own are 0): a sine knee motor
    # and a PD hip motor on leg_swing, under method auto (no elastic link: Adams); a PD knee
    # motor under the measured ground reaction (external forces from tables) on stance_grf.
    add_test(NAME cli.sensitivity.leg_swing
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_SENS} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/gait/leg_swing.yaml
              --set "links[1].joint.motor={sine: {offset: 1, amplitude: 3, omega: 5.094476, phase: 40}}"
              "--set=links[0].joint.motor=[{pd: {kp: 150, kd: 8, reference: {sine: {offset: 10, amplitude: 20, omega: 5.094476}}}}, null]"
              --key links[1].joint.motor.sine.amplitude --key links[1].joint.motor.sine.phase
              --key links[0].joint.motor[0].pd.kp --key links[0].joint.motor[0].pd.reference.sine.amplitude
              --key links[1].length.delta.sine.amplitude --key links[0].mass
              --t-end 0.5 --workdir ${RUN_WORK}/sens_leg_swing)
    add_test(NAME cli.sensitivity.leg_swing_adams
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_SENS} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/gait/leg_swing.yaml
              --set simulation.method=auto --method adams
              --set "links[1].joint.motor={sine: {offset: 1, amplitude: 3, omega: 5.094476, phase: 40}}"
              --key links[1].joint.motor.sine.omega --key links[1].com_ratio
              --t-end 0.5 --workdir ${RUN_WORK}/sens_leg_swing_adams)
    # The ground reaction's tables interpolate a 600 Hz record linearly: the powers have a kink
    # at every sample, which the run's 3-point quadrature of W integrates with an error that
    # changes with the steps, so the difference of two runs' W is noisy at the default step
    # (1e-4 relative: 4e-4 off); larger steps (1e-3; 1e-2 for the phase, 0.18 deg) bring it
    # to 5e-5, 3e-5 (noise falling as 1/h: the derivative agrees).
    add_test(NAME cli.sensitivity.stance_grf
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_SENS} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/gait/stance_grf.yaml
              "--set=links[1].joint.motor={pd: {kp: 80, kd: 4, reference: -5}}"
              --key links[1].joint.motor.pd.kp --key links[1].joint.motor.pd.kd
              --key links[0].mass --key links[1].rest_length
              --step 1e-3 --t-end 0.5 --workdir ${RUN_WORK}/sens_stance_grf)
    # The example as it is (no motor: the leg folds under the ground reaction).
    add_test(NAME cli.sensitivity.stance_grf_as_is
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_SENS} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/gait/stance_grf.yaml
              --key links[1].inertia --key links[0].com_ratio
              --t-end 0.5 --workdir ${RUN_WORK}/sens_stance_grf_as_is)
    add_test(NAME cli.sensitivity.stance_grf_phase
      COMMAND ${EXOSIM_TEST_PYTHON} ${CHECK_SENS} $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR}/gait/stance_grf.yaml
              "--set=links[1].joint.motor={pd: {kp: 80, kd: 4, reference: -5}}"
              --key links[1].length.delta.sine.phase
              --step 1e-2 --t-end 0.5 --workdir ${RUN_WORK}/sens_stance_grf_phase)
    # The design example (examples/design/optimize_knee.py, docs/design.md): two L-BFGS-B
    # iterations over exosim --sensitivity; skipped (77) without SciPy.
    add_test(NAME cli.design.optimize_knee
      COMMAND ${EXOSIM_TEST_PYTHON} ${EXOSIM_EXAMPLES_DIR}/design/optimize_knee.py
              --exosim $<TARGET_FILE:exosim> --maxiter 2 --grid 0 --workdir ${RUN_WORK}/design
              --plot ${RUN_WORK}/design/design_knee.png --json ${RUN_WORK}/design/result.json)
    set_tests_properties(cli.design.optimize_knee PROPERTIES SKIP_RETURN_CODE 77)
    foreach(case IN ITEMS singular budget unwritable summary_unwritable directory dev_full dev_null
                          bad_config replace same_file)
      if(case STREQUAL "dev_full" AND NOT EXISTS /dev/full)
        continue()
      endif()
      add_test(NAME cli.run.${case}
        COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_run_io.py $<TARGET_FILE:exosim>
                ${case} ${RUN_WORK}/${case}
        WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    endforeach()
    # exosim inverse and joint space (check_inverse.py): the run -> inverse round trip, the
    # joint reactions against Newton's law, noise and the filter, the z-up chart, bad motions.
    foreach(case IN ITEMS roundtrip reactions noise zup bad)
      add_test(NAME cli.inverse.${case}
        COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_inverse.py $<TARGET_FILE:exosim>
                ${case} ${RUN_WORK}/inverse_${case}
        WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    endforeach()
    # Output files at the edges: a replaced file's mode, SIGXFSZ under `ulimit -f`.
    foreach(case IN ITEMS keep_mode xfsz)
      add_test(NAME cli.run.edges.${case}
        COMMAND ${EXOSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_output_edges.py
                $<TARGET_FILE:exosim> ${case} ${RUN_WORK}/edges_${case}
        WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    endforeach()
  endif()
  # tools/plot.py on a run (when Debian's matplotlib and PyYAML are installed).
  if(DEFINED EXOSIM_TEST_PYTHON)
    execute_process(COMMAND ${EXOSIM_TEST_PYTHON} -c "import matplotlib, yaml"
                    RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
    find_program(EXOSIM_TEST_SH sh)
    if(no_matplotlib EQUAL 0 AND EXOSIM_TEST_SH)
      set(plot_work ${CMAKE_CURRENT_BINARY_DIR}/run_work/plot)
      add_test(NAME cli.run.plot
        COMMAND ${EXOSIM_TEST_SH} -c "set -e; mkdir -p \"$3\"; rm -f \"$3\"/two_legs.png
          \"$1\" run \"$2/two_legs.yaml\" -o \"$3/two_legs.csv\" --summary \"$3/two_legs.json\"
          \"$4\" \"$5\" \"$3/two_legs.csv\" -o \"$3/two_legs.png\" --summary \"$3/two_legs.json\" --config \"$2/two_legs.yaml\"
          test -s \"$3/two_legs.png\"" plot
                $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR} ${plot_work} ${EXOSIM_TEST_PYTHON}
                ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/plot.py)
      # cli.run.plot.<format>: the other trajectory formats, by extension and (a copy
      # without one) by content.
      foreach(format IN ITEMS jsonl sto)
        add_test(NAME cli.run.plot.${format}
          COMMAND ${EXOSIM_TEST_SH} -c "set -e; mkdir -p \"$3\"; rm -f \"$3\"/legs.$6.png \"$3\"/legs_$6.png
            \"$1\" run \"$2/two_legs.yaml\" -o \"$3/legs.$6\" --quiet
            \"$4\" \"$5\" \"$3/legs.$6\" -o \"$3/legs.$6.png\" --config \"$2/two_legs.yaml\"
            cp \"$3/legs.$6\" \"$3/legs_$6\"
            \"$4\" \"$5\" \"$3/legs_$6\" -o \"$3/legs_$6.png\"
            test -s \"$3/legs.$6.png\"; test -s \"$3/legs_$6.png\"" plot
                  $<TARGET_FILE:exosim> ${EXOSIM_EXAMPLES_DIR} ${plot_work} ${EXOSIM_TEST_PYTHON}
                  ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/plot.py ${format})
      endforeach()
    else()
      message(STATUS "tests/cli: matplotlib or PyYAML missing; cli.run.plot is skipped")
    endif()
  endif()
  find_program(EXOSIM_TEST_SH sh)
  if(EXOSIM_TEST_SH)
    add_test(NAME cli.run.sigint
      COMMAND ${EXOSIM_TEST_SH} ${CMAKE_CURRENT_SOURCE_DIR}/sigint.sh $<TARGET_FILE:exosim>
              run/long.yaml ${CMAKE_CURRENT_BINARY_DIR}/run_work/sigint
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
endif()

# Exit code 1: an internal error (an exception escaping a subcommand, i.e. a bug), through
# the fault-injection build exosim_fault (src/cli/CMakeLists.txt).
if(TARGET exosim_fault)
  foreach(command IN ITEMS eval run validate)
    if(command STREQUAL "run" AND NOT TARGET exodyn::sim)
      continue()
    endif()
    add_test(NAME cli.usage.internal_error.${command}
      COMMAND ${CMAKE_COMMAND} -DEXOSIM=$<TARGET_FILE:exosim_fault> -DEXPECT_EXIT=1
              "-DEXPECT_STDERR=exosim: internal error: fault injected by EXOSIM_INJECT_FAULT"
              -P ${RUN_EXOSIM} -- ${command} good/defaults.yaml
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(cli.usage.internal_error.${command} PROPERTIES ENVIRONMENT EXOSIM_INJECT_FAULT=1)
  endforeach()
endif()

# The tests of each further part of exosim, one file each.
foreach(part IN ITEMS validate equations template config_features output large gait sweep)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
endforeach()

# Unit tests of exosim_core.
if(NOT TARGET Catch2::Catch2)
  find_package(Catch2 2 REQUIRED)
endif()
# test_core.cpp and one test_<topic>.cpp per part of exosim_core.
file(GLOB exosim_core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(exosim_core_tests ${exosim_core_test_sources})
target_link_libraries(exosim_core_tests PRIVATE exosim_core Catch2::Catch2)
target_compile_options(exosim_core_tests PRIVATE ${EXODYN_TEST_COMPILE_OPTIONS})  # tests/CMakeLists.txt
set_target_properties(exosim_core_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.core COMMAND exosim_core_tests)

# A hang (a parser loop) must fail, not block the suite: 60 s each, 300 s in a sanitizer
# build (tools/ci/sanitize.sh), which runs exosim ten to twenty times slower.
set(exosim_cli_timeout 60)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(exosim_cli_timeout 300)
endif()
get_property(exosim_cli_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${exosim_cli_tests} PROPERTIES TIMEOUT ${exosim_cli_timeout} LABELS cli)

# The robustness suite, label robust (tests/robust/robust.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/../robust/robust.cmake)
